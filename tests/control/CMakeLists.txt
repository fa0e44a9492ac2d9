# SPDX-License-Identifier: MIT
# Control tests: the closed-loop and backend-agreement suites simulate/solve a lot, so
# they are optimised even in Debug builds (like tests/estimation). The closed loop needs
# the simulator and the sim<->MPC glue (fsd::closed_loop).
find_package(Ceres REQUIRED)
fsd_add_test_suite(control LIBS fsd::closed_loop fsd::io)
target_include_directories(fsd_control_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/agreement_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
