# SPDX-License-Identifier: MIT
# Mission example: the full autonomous stack (fsd::mission::AutonomousSystem: EKF, FastSLAM,
# gate tree, MPC) drives a two-lap trackdrive on a generated track in the simulator, which
# makes the sensor samples and cone detections and scores the run (laps, cones hit).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/fsd/install && cmake --build build
#   ./build/mission_example [seed]
cmake_minimum_required(VERSION 3.22)
project(fsd_example_mission LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS mission sim)
add_executable(mission_example main.cpp)
target_link_libraries(mission_example PRIVATE fsd::mission fsd::sim)
