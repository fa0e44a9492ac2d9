// SPDX-License-Identifier: MIT
#pragma once
// The full stack's tunings of its modules, measured in closed loop (the evidence for each
// is in docs/decisions/stack-defaults.md):
// AutonomousSystemOptions starts from these, and so does fsd-car's configuration, so the
// car runs what the simulator measured.
#include "fsd/control/mpc_options.hpp"
#include "fsd/estimation/vehicle_ekf_options.hpp"
#include "fsd/planning/gate_tree.hpp"
#include "fsd/slam/fast_slam_options.hpp"

namespace fsd::mission {

inline estimation::VehicleEkfOptions stack_ekf_options() {
  estimation::VehicleEkfOptions e;
  // The stack's controllers step the force (up to the MPC's 40 kN/s rate limit) and the
  // steering far faster than a human driver: the process noise must allow such jerks,
  // or the EKF's gate rejects every IMU and GSS sample after a hard braking step and the
  // filter diverges (docs/decisions/stack-defaults.md).
  e.rigid_body_noise.accel_m2ps5 = 2000.0;
  e.rigid_body_noise.yaw_rate_rad2ps3 = 20.0;
  return e;
}

inline slam::FastSlamOptions stack_slam_options() {
  slam::FastSlamOptions o;
  // Each value below: the evidence is in docs/decisions/stack-defaults.md.
  o.particles = 60;  // the particle count the closed-loop map and pose figures are met with
  // Open limit: in closed loop the kidnap search can re-seed the particles at a wrong
  // pose near the start area, which is worse than the drift it guards against.
  o.detect_kidnap = false;
  return o;
}

inline planning::GateTreeOptions stack_planner_options() {
  planning::GateTreeOptions p;
  // The stack keeps its last path for path_timeout_s when no gate path is found, so it
  // needs no fallback; and its 360° local map can hold more than one row of a colour, so a
  // one-boundary path (1.5 m inside a row) can run along the wrong row
  // (docs/decisions/stack-defaults.md).
  p.one_boundary_fallback = false;
  return p;
}

inline control::MpcOptions stack_mpc_options() {
  control::MpcOptions m;
  // The car's corners must clear the apex cones by more than the SLAM pose error
  // (up to 0.3 m), so the plan stays closer to the centerline than the lane allows
  // (docs/decisions/stack-defaults.md).
  m.lane_half_width_m = 0.35;
  // The MPC takes over at the end of lap 1 from its initial guess: one converged first
  // plan, instead of seconds of one-iteration plans that break the friction rows.
  m.cold_start_sqp_iterations = 30;
  // A plan at full lock leaves no steering to correct a slide wider than the model
  // says (tight hairpins at ~5 m/s): the plan keeps a reserve of the lock, the command
  // may use all of it. Too large a reserve and the plan cannot follow the tightest
  // hairpins at all (docs/decisions/stack-defaults.md).
  m.planned_steer_fraction = 0.95;
  return m;
}

}  // namespace fsd::mission
