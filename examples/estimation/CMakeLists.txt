# SPDX-License-Identifier: MIT
# EKF example: the 8-state vehicle EKF on a CSV of IMU, GNSS and ground-speed samples
# (samples.csv, truth.csv; written by make_samples.py), with a GNSS outage at the end.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fsd/install && cmake --build build
#   ./build/estimation_example   (run from this folder)
cmake_minimum_required(VERSION 3.22)
project(fsd_example_estimation LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS estimation)
add_executable(estimation_example main.cpp)
target_link_libraries(estimation_example PRIVATE fsd::estimation)
