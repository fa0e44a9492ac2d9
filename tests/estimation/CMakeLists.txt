# SPDX-License-Identifier: MIT
# Ceres only for ceres::Jet (fsd/estimation/autodiff.hpp is tested against the
# analytic Jacobians). The statistical/stress suites run 1e5..1e6 filter cycles
# and the closed-loop suite simulates minutes of driving, so those files are
# optimised even in Debug builds to keep the suite fast. The closed-loop suite
# also needs the simulator and the sim<->EKF glue (fsd::closed_loop).
find_package(Ceres REQUIRED)
fsd_add_test_suite(estimation LIBS Ceres::ceres fsd::closed_loop fsd::io)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/stress_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/consistency_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
