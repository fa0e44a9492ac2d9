# SPDX-License-Identifier: MIT
# The accuracy-vs-range figure (thousands of fits) and the end-to-end test on
# full-resolution rendered frames are optimised even in Debug builds.
fsd_add_test_suite(vision)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/fitter_accuracy_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/end_to_end_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
