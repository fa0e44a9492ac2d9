# SPDX-License-Identifier: MIT
# Ceres is used only for ceres::Jet (the spline is differentiated by the MPC).
# fsd::sim and fsd::io give the detector-view evaluation its tracks, oracle lap and
# simulated cone detector (tests only: the planning library depends on neither).
find_package(Ceres REQUIRED)
fsd_add_test_suite(planning LIBS Ceres::ceres fsd::sim fsd::io)
# The detector-view test can draw its failure cases (FSD_PLANNING_FIGURES=DIR) with the
# OpenCV canvas of fsd::plot when it is built.
if(TARGET fsd_plot)
  target_link_libraries(fsd_planning_tests PRIVATE fsd::plot)
  target_compile_definitions(fsd_planning_tests PRIVATE FSD_HAVE_CANVAS)
endif()
# The closed-loop oracle laps and the 100 generated tracks are optimised even in Debug
# builds (and under the sanitizers) to keep the suite fast.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/detector_view_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/generated_tracks_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/local_view_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/race_line_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/reference_lines_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
