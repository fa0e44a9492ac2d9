# SPDX-License-Identifier: MIT
# EBS example: the check-up of a healthy emergency brake system, the same start with
# one sensor fault, and the campaign over every single fault.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fsd/install && cmake --build build
#   ./build/ebs_example
cmake_minimum_required(VERSION 3.22)
project(fsd_example_ebs LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS ebs)
add_executable(ebs_example main.cpp)
target_link_libraries(ebs_example PRIVATE fsd::ebs)
