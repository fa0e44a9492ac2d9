# SPDX-License-Identifier: MIT
# Perception example: the Ceres ConeFitter on cone keypoints (projected by the camera
# model with pixel noise, and a stereo depth with 2 % noise).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fsd/install && cmake --build build
#   ./build/perception_example
cmake_minimum_required(VERSION 3.22)
project(fsd_example_perception LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS perception)
add_executable(perception_example main.cpp)
target_link_libraries(perception_example PRIVATE fsd::perception)
