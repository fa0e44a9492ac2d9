# SPDX-License-Identifier: MIT
# The apps' shared headers, header only: json.hpp (their JSON output, nlohmann-json) and
# cli.hpp (CLI11 parsing with --help/--version and exit codes, output-path checks), which
# reads fsd/version.hpp from the build tree.
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
add_library(fsd_app_common INTERFACE)
target_link_libraries(fsd_app_common INTERFACE CLI11::CLI11)
target_include_directories(fsd_app_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${FSD_GENERATED_INCLUDE_DIR})
target_link_libraries(fsd_app_common INTERFACE nlohmann_json::nlohmann_json)
