# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.22)
project(fsd VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Formula Student Driverless autonomous stack")

# An optimised build unless told otherwise: colcon and a plain `cmake -S . -B build` pass
# no build type, and the algorithms are meant to run in real time.
get_property(FSD_MULTI_CONFIG GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(PROJECT_IS_TOP_LEVEL AND NOT FSD_MULTI_CONFIG AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Debug, Release, RelWithDebInfo, MinSizeRel)" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache as the compiler launcher when the machine has it: a rebuild on the same machine
# (CI after a local build, the asan preset after the release one) recompiles only what changed.
find_program(FSD_CCACHE ccache)
if(FSD_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${FSD_CCACHE}")
endif()

# Tests, benchmarks and apps are only on by default when fsd is the top-level
# project, so a team that adds fsd with add_subdirectory() gets the libraries only.
option(FSD_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(FSD_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(FSD_BUILD_APPS "Build the command-line apps" ${PROJECT_IS_TOP_LEVEL})
option(FSD_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(FSD_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(FsdModule)
include(FsdData)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# fsd/version.hpp (fsd::version_string, ...) from project()'s VERSION, in the build tree's
# include/ (every module's include path, cmake/FsdModule.cmake; installed by FsdPackage).
set(FSD_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in ${FSD_GENERATED_INCLUDE_DIR}/fsd/version.hpp @ONLY)

if(FSD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(FSD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Modules in dependency order. A module exists when src/<m>/CMakeLists.txt does,
# so modules can be developed in their own folders without touching this file.
set(FSD_MODULE_ORDER core models io estimation perception vision plot slam planning
    control ebs mission sim can car closed_loop campaign)
set(FSD_SKIP_MODULES "" CACHE STRING "Modules not to build (e.g. while one is being developed)")
foreach(m IN LISTS FSD_MODULE_ORDER)
  if(EXISTS "${PROJECT_SOURCE_DIR}/src/${m}/CMakeLists.txt" AND NOT m IN_LIST FSD_SKIP_MODULES)
    add_subdirectory(src/${m})
  endif()
endforeach()

# Umbrella target: everything that was built.
add_library(fsd_fsd INTERFACE)
add_library(fsd::fsd ALIAS fsd_fsd)
set_target_properties(fsd_fsd PROPERTIES EXPORT_NAME fsd)
get_property(FSD_BUILT_MODULES GLOBAL PROPERTY FSD_BUILT_MODULES)
foreach(m IN LISTS FSD_BUILT_MODULES)
  target_link_libraries(fsd_fsd INTERFACE fsd_${m})
endforeach()
install(TARGETS fsd_fsd EXPORT fsdTargets)

if(FSD_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FSD_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(FSD_BUILD_APPS)
  add_subdirectory(apps)
  if(FSD_BUILD_TESTS)
    add_subdirectory(tests/apps)  # end-to-end tests of the apps
  endif()
endif()
if(FSD_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

include(FsdPackage)
