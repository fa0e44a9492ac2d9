# SPDX-License-Identifier: MIT
# Unit tests: one gtest binary per module, built from tests/<module>/*_test.cpp.
# Shared test helpers (allocation counter, data paths) live in tests/support.
add_library(fsd_test_support STATIC support/alloc_counter.cpp support/source_dir.cpp)
target_include_directories(fsd_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(fsd_test_support PUBLIC fsd::core)
target_compile_definitions(fsd_test_support PRIVATE FSD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

get_property(FSD_BUILT_MODULES GLOBAL PROPERTY FSD_BUILT_MODULES)
foreach(m IN LISTS FSD_BUILT_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})   # module needs extra libraries or settings
  else()
    fsd_add_test_suite(${m})
  endif()
endforeach()
