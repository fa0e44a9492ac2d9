// SPDX-License-Identifier: MIT
#pragma once
// fsd::closed_loop — the simulator joined with the stack (header-only but for the
// configuration file; depends on fsd::sim, fsd::mission, fsd::car, fsd::vision): simulated
// sensors -> EKF samples and SLAM frames, the stack, EKF, SLAM and MPC drivers, camera
// perception on rendered images, the stack through the car's CAN loop, and the
// simulator's configuration file (sim_config.hpp).
#include "fsd/closed_loop/as_start.hpp"
#include "fsd/closed_loop/camera_perception_driver.hpp"
#include "fsd/closed_loop/camera_scene.hpp"
#include "fsd/closed_loop/estimating_driver.hpp"
#include "fsd/closed_loop/module_failure_log.hpp"
#include "fsd/closed_loop/mpc_driver.hpp"
#include "fsd/closed_loop/recording_stack_driver.hpp"
#include "fsd/closed_loop/rendered_car_cameras.hpp"
#include "fsd/closed_loop/sim_config.hpp"
#include "fsd/closed_loop/slam_driver.hpp"
#include "fsd/closed_loop/stack_driver.hpp"
