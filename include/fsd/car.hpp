// SPDX-License-Identifier: MIT
#pragma once
// fsd::car — the stack on the car: CAN I/O over the car's DBC, the loop that steps
// AutonomousSystem, the cameras' perception (on the loop's thread or its own), cone-frame
// logs and recordings, and fsd-car's configuration file (compiled; depends on fsd::can,
// fsd::mission, fsd::ebs, fsd::vision, fsd::perception, yaml-cpp).
#include "fsd/car/can_io.hpp"
#include "fsd/car/car_loop.hpp"
#include "fsd/car/cameras.hpp"
#include "fsd/car/config.hpp"
#include "fsd/car/config_schema.hpp"
#include "fsd/car/perception_worker.hpp"
