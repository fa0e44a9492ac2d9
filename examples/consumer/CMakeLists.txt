# SPDX-License-Identifier: MIT
# Minimal project using fsd. Copy this folder, then:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fsd/install && cmake --build build
cmake_minimum_required(VERSION 3.22)
project(my_team_stack LANGUAGES CXX)
find_package(fsd CONFIG REQUIRED COMPONENTS core models io)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fsd::io fsd::models)
