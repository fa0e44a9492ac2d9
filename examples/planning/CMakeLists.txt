# SPDX-License-Identifier: MIT
# Planning example: the gate-tree centerline of a cones file (track.csv, written by
# make_track.py), compared with the file's true centerline.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fsd/install && cmake --build build
#   ./build/planning_example [track.csv]   (run from this folder)
cmake_minimum_required(VERSION 3.22)
project(fsd_example_planning LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS io planning)
add_executable(planning_example main.cpp)
target_link_libraries(planning_example PRIVATE fsd::io fsd::planning)
