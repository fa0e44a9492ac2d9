# SPDX-License-Identifier: MIT
# A team's package beside fsd in a colcon workspace: colcon builds fsd first (this
# package's package.xml depends on it) and puts its install space on CMAKE_PREFIX_PATH.
cmake_minimum_required(VERSION 3.22)
project(fsd_colcon_consumer LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS core models io planning)
add_executable(fsd_colcon_consumer main.cpp)
target_link_libraries(fsd_colcon_consumer PRIVATE fsd::io fsd::planning)
install(TARGETS fsd_colcon_consumer RUNTIME DESTINATION bin)
