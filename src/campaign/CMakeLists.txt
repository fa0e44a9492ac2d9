# SPDX-License-Identifier: MIT
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

# Campaigns of fsd-sim runs: the campaign file, its cases, running them as processes
# (POSIX), their results and the report. Compiled: it does I/O and starts processes.
# fsd::sim only for the names of its track families.
fsd_add_module(campaign
  SOURCES campaign_spec.cpp campaign_file.cpp yaml_fields.cpp case.cpp case_hash.cpp prepared_case.cpp
          criteria.cpp case_result.cpp manifest.cpp atomic_file.cpp progress.cpp report.cpp process.cpp
          runner.cpp slurm.cpp
  DEPS fsd::core
  PRIVATE_DEPS fsd::io fsd::sim yaml-cpp nlohmann_json::nlohmann_json
  FIND_DEPENDENCIES "yaml-cpp" "nlohmann_json")
target_include_directories(fsd_campaign PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# GCC 12 at -O3 reports a false -Wrestrict on `"text" + std::string` (GCC bug 105329),
# which the case ids and error messages use throughout.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(fsd_campaign PRIVATE -Wno-restrict)
endif()
