# Ceres only for ceres::Jet (fsd/estimation/autodiff.hpp is tested against the
# analytic Jacobians). The statistical/stress suites run 1e5..1e6 filter cycles,
# so that one file is optimised even in Debug builds to keep the suite fast.
find_package(Ceres REQUIRED)
fsd_add_test_suite(estimation LIBS Ceres::ceres)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/stress_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/consistency_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
