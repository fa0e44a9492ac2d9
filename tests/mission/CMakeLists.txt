# Mission tests. The full-stack closed loop needs the simulator and the sim<->stack glue
# in apps/common; it simulates a lot, so that file is optimised even in Debug builds.
fsd_add_test_suite(mission LIBS fsd::sim fsd::io)
target_include_directories(fsd_mission_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/common)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/autonomous_system_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/stack_missions_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/finish_line_test.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/generalisation_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
