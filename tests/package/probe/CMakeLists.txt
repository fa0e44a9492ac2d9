# SPDX-License-Identifier: MIT
# Configure-only probe: find_package(fsd COMPONENTS ${FSD_PROBE_COMPONENTS}). run.sh uses
# it to check that asking for perception, vision or control does search for Ceres,
# OpenCV or NLopt (so the trap prefix of the main package test would catch a search).
cmake_minimum_required(VERSION 3.22)
project(fsd_package_probe LANGUAGES CXX)
find_package(fsd CONFIG REQUIRED COMPONENTS ${FSD_PROBE_COMPONENTS})
