# SPDX-License-Identifier: MIT
# Control example: the MPC (real-time-iteration SQP) drives two laps of an oval centerline
# in closed loop against the blended vehicle model; how far the car strays from the line.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fsd/install && cmake --build build
#   ./build/control_example
cmake_minimum_required(VERSION 3.22)
project(fsd_example_control LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS control)
add_executable(control_example main.cpp)
target_link_libraries(control_example PRIVATE fsd::control)
