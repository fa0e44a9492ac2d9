# SPDX-License-Identifier: MIT
# The closed-loop suite simulates laps in fsd::sim with the vehicle EKF (glue in
# fsd/closed_loop/slam_driver.hpp); it and the kidnap/prior suite are optimised even in
# Debug builds to keep the suite fast.
fsd_add_test_suite(slam LIBS fsd::closed_loop fsd::io)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/modes_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/fast_slam_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
