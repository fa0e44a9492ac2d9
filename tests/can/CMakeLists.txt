# SPDX-License-Identifier: MIT
# The 10^6-line mutation test is optimised even in Debug builds to keep the suite fast.
fsd_add_test_suite(can)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/candump_mutation_test.cpp
                            PROPERTIES COMPILE_OPTIONS "-O2")
# GCC 12 at -O3 reports a false -Wrestrict on std::string assignment (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(fsd_can_tests PRIVATE -Wno-restrict)
endif()
