// SPDX-License-Identifier: MIT
#pragma once
// What goes into and comes out of the stack's step (fsd::mission::AutonomousSystem), and
// the stack's phase and fault vocabulary shared by its parts.
#include <cstdint>
#include <span>
#include <string_view>

#include "fsd/core/pose2.hpp"
#include "fsd/estimation/sensor_samples.hpp"
#include "fsd/mission/as_state_machine.hpp"
#include "fsd/slam/fast_slam.hpp"

namespace fsd::mission {

enum class StackFault : std::uint8_t {
  none,
  estimator_invalid,   ///< the EKF is not initialised after Go or its state is not finite
  slam_diverged,       ///< kidnap alarm in localisation or a non-finite SLAM pose
  no_path,             ///< the local planner found no path for path_timeout_s (or no mission path)
  map_not_closed,      ///< after lap 1 the full-map centerline did not close
  mpc_failed,          ///< the MPC failed twice in a row
  no_progress,         ///< driving (mapping lap, racing) but not moving for stall_timeout_s
};

constexpr std::string_view to_string(StackFault f) noexcept {
  switch (f) {
    case StackFault::none: return "none";
    case StackFault::estimator_invalid: return "estimator_invalid";
    case StackFault::slam_diverged: return "slam_diverged";
    case StackFault::no_path: return "no_path";
    case StackFault::map_not_closed: return "map_not_closed";
    case StackFault::mpc_failed: return "mpc_failed";
    case StackFault::no_progress: return "no_progress";
  }
  return "invalid";
}

enum class StackPhase : std::uint8_t { waiting, mapping, racing, stopping, stopped, inspecting };

constexpr std::string_view to_string(StackPhase p) noexcept {
  switch (p) {
    case StackPhase::waiting: return "waiting";
    case StackPhase::mapping: return "mapping";
    case StackPhase::racing: return "racing";
    case StackPhase::stopping: return "stopping";
    case StackPhase::stopped: return "stopped";
    case StackPhase::inspecting: return "inspecting";
  }
  return "invalid";
}

/// One cone frame: the cones seen at capture time t_s, in the vehicle frame.
struct ConeFrame {
  double t_s = 0.0;
  std::span<const slam::ConeObservation> cones;
};

struct StackInput {
  double t_s = 0.0;
  AsInputs as{};                                   ///< ASMS, EBS armed, Go, emergency (t_s is set here)
  std::span<const estimation::SensorSample> samples;  ///< arrived since the last step, time order
  std::span<const ConeFrame> cone_frames;         ///< arrived since the last step, capture-time order
  double steer_rad = 0.0;                          ///< measured steering angle
};

struct StackOutput {
  double steer_rad = 0.0;
  double force_N = 0.0;
  AsOutputs as{};
  StackPhase phase = StackPhase::waiting;
  StackFault fault = StackFault::none;
  const char* reason = "";   ///< why the phase/fault is what it is (static text)
  Pose2d pose{};             ///< the stack's pose (SLAM best particle)
  int laps = 0;              ///< start-line crossings counted by the stack
};

}  // namespace fsd::mission
