# SPDX-License-Identifier: MIT
# Mission tests. The full-stack closed loop needs the simulator and the sim<->stack glue
# (fsd::closed_loop); it simulates a lot, so that file is optimised even in Debug builds.
fsd_add_test_suite(mission LIBS fsd::closed_loop fsd::io)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/autonomous_system_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/stack_missions_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/finish_line_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/generalisation_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/hairpin_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/track_cones_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
