# SPDX-License-Identifier: MIT
find_package(CLI11 REQUIRED)
add_executable(fsd-campaign main.cpp campaign_plot.cpp)
target_link_libraries(fsd-campaign PRIVATE fsd::campaign fsd::plot fsd_app_common CLI11::CLI11)
fsd_warnings(fsd-campaign PRIVATE)
install(TARGETS fsd-campaign RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(fsd-campaign PRIVATE -Wno-restrict)  # GCC bug 105329, as in src/campaign
endif()
