# SPDX-License-Identifier: MIT
# FastSLAM example: one mapping lap over recorded cone frames (frames.csv, written by
# make_frames.py), the map and the pose compared with the truth in the same file.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fsd/install && cmake --build build
#   ./build/slam_example   (run from this folder)
cmake_minimum_required(VERSION 3.22)
project(fsd_example_slam LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS slam)
add_executable(slam_example main.cpp)
target_link_libraries(slam_example PRIVATE fsd::slam)
