# SPDX-License-Identifier: MIT
# One Google Benchmark binary per module: benchmarks/<module>_bench.cpp -> fsd_<module>_bench.
# A benchmark is built only when its module was built. Benchmarks that need extra
# libraries (NLopt, OpenCV) list them in FSD_BENCH_LIBS_<module> below.
# bench_ratio.hpp gives FSD_COMPARE(ours, baseline) and FSD_BENCHMARK_MAIN(), which
# prints the speed-up of each pair measured in the same run.
find_package(Ceres REQUIRED)
set(FSD_BENCH_LIBS_models Ceres::ceres)
set(FSD_BENCH_LIBS_sim fsd::io)
# The planning benchmark reads FSG19 (built into fsd::io) and EUFS comp_2021 from data/.
set(FSD_BENCH_LIBS_planning fsd::io)
set(FSD_BENCH_LIBS_control Ceres::ceres)
# The perception benchmark runs cv::solvePnP, the colour detector and the renderer of fsd::vision.
set(FSD_BENCH_LIBS_perception fsd::vision)

get_property(FSD_BUILT_MODULES GLOBAL PROPERTY FSD_BUILT_MODULES)
foreach(m IN LISTS FSD_BUILT_MODULES)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${m}_bench.cpp)
  if(EXISTS ${src})
    add_executable(fsd_${m}_bench ${src})
    target_link_libraries(fsd_${m}_bench PRIVATE fsd::${m} ${FSD_BENCH_LIBS_${m}} benchmark::benchmark)
    target_include_directories(fsd_${m}_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    fsd_warnings(fsd_${m}_bench PRIVATE)
    set_property(GLOBAL APPEND PROPERTY FSD_BENCHMARKS fsd_${m}_bench)
  endif()
endforeach()
# Benchmarks that read committed files (the CenterNet model, track files) find them from
# the source tree's absolute path; __FILE__ is no help, ccache may make it relative.
foreach(b IN ITEMS fsd_perception_bench fsd_planning_bench)
  if(TARGET ${b})
    target_compile_definitions(${b} PRIVATE FSD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endforeach()
# Racing lines: the layouts come from the simulator (FSG19, a generated track) and the
# minimum-curvature baseline is NLopt's L-BFGS with bounds.
if(TARGET fsd_planning_bench AND TARGET fsd_sim AND TARGET fsd_io)
  find_package(NLopt REQUIRED)
  add_executable(fsd_raceline_bench ${CMAKE_CURRENT_SOURCE_DIR}/raceline_bench.cpp)
  target_link_libraries(fsd_raceline_bench PRIVATE fsd::planning fsd::sim fsd::io NLopt::nlopt benchmark::benchmark)
  target_include_directories(fsd_raceline_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  fsd_warnings(fsd_raceline_bench PRIVATE)
  set_property(GLOBAL APPEND PROPERTY FSD_BENCHMARKS fsd_raceline_bench)
endif()
