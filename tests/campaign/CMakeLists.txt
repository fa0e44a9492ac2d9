# SPDX-License-Identifier: MIT
# fsd::campaign: the campaign file, case expansion and hashes, the runner (with a stand-in
# simulator script), criteria and the report's aggregation.
find_package(yaml-cpp REQUIRED)
fsd_add_test_suite(campaign LIBS yaml-cpp)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(fsd_campaign_tests PRIVATE -Wno-restrict)  # GCC bug 105329, as in src/campaign
endif()
# The shipped campaigns' profiles are checked with the simulator's own config loader.
if(TARGET fsd_closed_loop)
  target_link_libraries(fsd_campaign_tests PRIVATE fsd::closed_loop)
endif()
