#pragma once
// The full stack's tunings of its modules, measured in closed loop (docs/missions.md):
// AutonomousSystemOptions starts from these, and so does fsd-car's configuration, so the
// car runs what the simulator measured.
#include "fsd/control/mpc_options.hpp"
#include "fsd/estimation/vehicle_ekf_options.hpp"
#include "fsd/planning/gate_tree.hpp"
#include "fsd/slam/fast_slam_options.hpp"

namespace fsd::mission {

inline estimation::VehicleEkfOptions stack_ekf_options() {
  estimation::VehicleEkfOptions e;
  // The stack's controllers change the force by up to 40 kN/s (the MPC's rate
  // limit; the mapping lap's speed loop steps it) and the steering by up to the
  // actuator's rate: the default jerk and yaw-acceleration densities (20, 0.2) are
  // tuned for a human-like driver and made the EKF's gate reject every IMU and GSS
  // sample after a braking step at 25 m/s, after which it diverged (generated
  // track 2, lap 2: 5 m off within 0.6 s, the car left the track). docs/missions.md.
  e.rigid_body_noise.accel_m2ps5 = 2000.0;
  e.rigid_body_noise.yaw_rate_rad2ps3 = 20.0;
  return e;
}

inline slam::FastSlamOptions stack_slam_options() {
  slam::FastSlamOptions o;
  o.particles = 60;  // as the closed-loop SLAM tests (docs/slam.md)
  // The kidnap search re-seeded the particles at a wrong pose near the start/finish
  // area in closed loop (generated track 1, lap 3: a 5.7 m jump, then a 180° flip)
  // and the car left the track; off in the stack until that is understood.
  o.detect_kidnap = false;
  return o;
}

inline planning::GateTreeOptions stack_planner_options() {
  planning::GateTreeOptions p;
  // The one-boundary fallback helps single views (docs/planning.md), but the stack has a
  // memory: without a gate path it keeps its last path for path_timeout_s. With the
  // fallback on, the mapping lap on FSG19 touched cones during a GNSS outage (1) and with
  // 1.5 false positives per frame (2): the 360 deg local map holds more than one row, and
  // a path 1.5 m inside a row of a wider lane runs close to it.
  p.one_boundary_fallback = false;
  return p;
}

inline control::MpcOptions stack_mpc_options() {
  control::MpcOptions m;
  // Racing laps on the 23-track set, 10 laps at 3 sensor seeds (69 runs; docs/missions.md):
  // at 0.5 m the car's corners passed the apex cones with ~0.16 m to spare and the SLAM
  // pose error (up to 0.3 m) took that; 0.35 m costs ~2 % of lap time (racing laps
  // stay <= 1.03 x the QSS bound off comp_2021).
  m.lane_half_width_m = 0.35;
  // The MPC takes over at the end of lap 1 from its initial guess: a converged first plan
  // instead of seconds of plans that break the friction rows (random 13's lap 2: 1.03 x
  // with one iteration, 0.93 x; one solve of ~30 iterations, once).
  m.cold_start_sqp_iterations = 30;
  // comp_2021's racing hits were the front corner on the outer cone of its ~2.5 m
  // centre-radius hairpins, at full lock and ~5 m/s: the plan used all of the lock and
  // the car slid wider than the model said. A 5 % reserve in the plan (stage 2 on; the
  // command keeps the full lock) slows those corners a little. 40 sensor seeds, 10 laps:
  // 54 cones in 31 runs at 1.0, 6 in 3 at 0.95, all of them in the take-over lap; with
  // the cold-start guess that tracks the centerline (control::initial_guess), 80 seeds:
  // 74 in 50 at 1.0, none at 0.95 (after the 2026-12-22 gate-tree retune: one in a racing
  // lap, plus two in the stop after the finish; docs/missions.md).
  // Below ~0.92 the plan cannot follow the hairpin (0.75: every run stalled).
  m.planned_steer_fraction = 0.95;
  return m;
}

}  // namespace fsd::mission
