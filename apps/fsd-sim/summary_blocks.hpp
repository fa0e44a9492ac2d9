// SPDX-License-Identifier: MIT
#pragma once
// fsd-sim's summary.json blocks and console lines of the closed-loop drivers' figures
// (fsd::closed_loop): the EKF's errors, FastSLAM's map, the MPC's solves, the camera
// perception's counts and the stack's per-module timings and failures.
#include <cstddef>
#include <string>

#include "fsd/car/cameras.hpp"
#include "fsd/closed_loop/camera_perception_driver.hpp"
#include "fsd/closed_loop/estimating_driver.hpp"
#include "fsd/closed_loop/module_failure_log.hpp"
#include "fsd/closed_loop/mpc_driver.hpp"
#include "fsd/closed_loop/slam_driver.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "json.hpp"

namespace fsd::app {

/// `estimation`: the RMSE figures and the time in each fallback mode.
Json estimation_json(const closed_loop::EstimationErrors& e, const estimation::VehicleEkf& ekf);
/// `slam`: the map at the freeze and the pose errors (after SlamDriver::finish()).
Json slam_json(const closed_loop::SlamErrors& e, std::size_t particles);
/// `control` for runs driven by the MPC (--driver mpc).
Json control_json(const closed_loop::ControlStats& s);
/// `perception` with the simulator's rendered stereo cameras (--driver oracle).
Json camera_perception_json(const closed_loop::CameraPerceptionStats& s);
/// `perception` with the car's rendered mono cameras (--driver stack).
Json car_camera_json(const car::CarCameraCounts& n, const char* detector);
/// `modules`: per module median / p99 / max run time [ms], calls and failures (see
/// fsd::mission::StackTimings for what they count); with a failure log, also the last
/// failure's reason and time (`last_failure`, `last_failure_t_s`, null without failures).
Json stack_modules_json(const mission::AutonomousSystem& s, const closed_loop::ModuleFailureLog* log);
/// One line per module (+ the failures' times and last reason with a log): the console
/// summary and the report's module table.
std::string stack_modules_text(const mission::AutonomousSystem& s, const closed_loop::ModuleFailureLog* log);

}  // namespace fsd::app
