# SPDX-License-Identifier: MIT
# Must FAIL to configure: asks for a component fsd does not have.
cmake_minimum_required(VERSION 3.22)
project(fsd_bad_component LANGUAGES CXX)
find_package(fsd CONFIG REQUIRED COMPONENTS core warp_drive)
