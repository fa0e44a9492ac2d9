# SPDX-License-Identifier: MIT
# CAN example: decode a candump log (drive.log) with a DBC (vehicle.dbc).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fsd/install && cmake --build build
#   ./build/can_example [vehicle.dbc drive.log]   (run from this folder)
cmake_minimum_required(VERSION 3.22)
project(fsd_example_can LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS can)
add_executable(can_example main.cpp)
target_link_libraries(can_example PRIVATE fsd::can)
