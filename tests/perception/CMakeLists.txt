# SPDX-License-Identifier: MIT
# The RANSAC and fitter statistics run 1e5-point clouds and hundreds of fits; they
# are optimised even in Debug builds to keep the suite fast.
fsd_add_test_suite(perception)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/ground_plane_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/cone_fitter_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
