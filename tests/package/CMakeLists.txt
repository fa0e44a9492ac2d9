# SPDX-License-Identifier: MIT
# Consumes an installed fsd exactly as another team would, asking only for the
# components that need Eigen (and yaml-cpp for io). tests/package/run.sh configures it
# with a prefix whose Ceres, OpenCV and NLopt package configs stop CMake with an error,
# so a config that searched for them fails here.
cmake_minimum_required(VERSION 3.22)
project(fsd_package_test LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS core models io planning)
foreach(target fsd::perception fsd::vision fsd::control fsd::mission fsd::fsd Ceres::ceres)
  if(TARGET ${target})
    message(FATAL_ERROR "package test: ${target} exists, but only core, models, io and planning were asked for")
  endif()
endforeach()
add_executable(package_test main.cpp)
target_link_libraries(package_test PRIVATE fsd::io fsd::models fsd::planning)
