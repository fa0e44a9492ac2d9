# SPDX-License-Identifier: MIT
# find_package(fsd) without components loads every installed module and fsd::fsd.
cmake_minimum_required(VERSION 3.22)
project(fsd_umbrella_test LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED)
add_executable(umbrella_test umbrella.cpp)
target_link_libraries(umbrella_test PRIVATE fsd::fsd)
