// SPDX-License-Identifier: MIT
#pragma once
// Options of the MPC (paper, "Planning and Control"): horizon, weights of the
// contouring cost, bounds and the solver settings shared by both backends.
#include <cmath>
#include <string>

#include "fsd/models/blended_model.hpp"
#include "fsd/models/vehicle_params.hpp"

namespace fsd::control {

struct MpcOptions {
  int horizon = 40;        ///< H stages
  double dt_s = 0.05;      ///< stage length
  int rk4_substeps = 1;    ///< RK4 steps per stage for the vehicle model

  // Cost: sum q_D dD^2 + q_phi phi^2 - q_vx vx - q_p dp + q_s S^2 + q_s1 S + q_d d.
  double q_contour = 4.0;        ///< q_d, per m^2 of squared distance to the centerline point p
  double q_speed = 0.2;          ///< q_vx, per m/s
  double q_progress = 1.0;       ///< q_p, per m of progress
  double q_steer_rate = 0.5;     ///< q_phi, per (rad/s)^2
  double q_force_rate = 2.0;     ///< q_D, per kN^2 of force change per stage
  double q_slack = 1000.0;       ///< q_s, per S^2
  double q_slack_linear = 200.0; ///< exact-penalty part of the slack cost, per S
  double q_yaw_rate = 0.05;      ///< small damping on r (per (rad/s)^2), keeps the GN Hessian definite

  // Constraints.
  /// |lateral offset| <= this + S (paper: d <= 0.7^2 + S). 0.5 m from the car and the cones:
  /// a 3 m lane (cone centres 1.5 m out) minus the small cone base radius 0.114 m minus half
  /// the overall width 0.725 m leaves 0.66 m for the car centre when parallel to the lane;
  /// the front corner sweeps 0.1-0.15 m further out at the heading errors of a corner.
  /// With the paper's 0.7 m the car knocked cones on 2 of 8 generated tracks in 2 laps.
  double lane_half_width_m = 0.5;
  double grip_margin = 0.92;          ///< G: friction ellipse radius as a fraction of the grip
  double max_speed_mps = 30.0;
  /// Steering bound of the plan from stage 2 on, as a fraction of max_steer_rad; the
  /// command (stage 1) keeps the full lock. Below 1 the plan keeps a steering reserve: a
  /// corner the plan could only take at full lock is planned slower, and the reserve is
  /// there when the car slides wider than the model predicts. It must stay above what the
  /// tightest corner of the centerline needs at walking pace, or the plan cannot follow
  /// it at all (comp_2021's ~2.5 m centre-radius hairpins need 0.92 of the lock).
  double planned_steer_fraction = 1.0;
  double max_progress_step_m = 2.0;   ///< upper bound of dp per stage (40 m/s)
  double max_force_rate_kNps = 40.0;  ///< |dD| / dt
  BlendOptions blend{};
  double kinematic_relaxation_s = 0.05;

  // Solver.
  int sqp_iterations = 1;      ///< RTI: 1 (or 2) per control step; tests use more to converge
  /// The first solve (after create, reset or a solver failure) starts from initial_guess,
  /// far from a solution: it runs max(this, sqp_iterations) iterations. With one, the
  /// stack's racing plans broke the friction rows for ~8 s after the MPC took over.
  int cold_start_sqp_iterations = 1;
  double sqp_tolerance = 1e-6; ///< stop when the step is this small (scaled units)
  int qp_max_iterations = 40;
  double qp_tolerance = 1e-5;  ///< interior point: complementarity and residuals (max norm)
  double regularisation = 1e-6;

  bool valid(std::string* why = nullptr) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
    if (horizon < 2 || horizon > 400) return fail("horizon must be in [2, 400]");
    if (!pos(dt_s) || dt_s > 0.5) return fail("dt_s must be in (0, 0.5]");
    if (rk4_substeps < 1 || rk4_substeps > 20) return fail("rk4_substeps must be in [1, 20]");
    if (!pos(q_contour) || !nonneg(q_speed) || !nonneg(q_progress) || !pos(q_steer_rate) ||
        !pos(q_force_rate) || !pos(q_slack) || !nonneg(q_slack_linear) || !nonneg(q_yaw_rate))
      return fail("weights must be finite; q_contour, q_steer_rate, q_force_rate, q_slack > 0");
    if (!pos(lane_half_width_m)) return fail("lane_half_width_m must be > 0");
    if (!(grip_margin > 0.0 && grip_margin <= 1.5)) return fail("grip_margin must be in (0, 1.5]");
    if (!pos(max_speed_mps) || !pos(max_progress_step_m) || !pos(max_force_rate_kNps))
      return fail("max_speed_mps, max_progress_step_m, max_force_rate_kNps must be > 0");
    if (!(planned_steer_fraction > 0.0 && planned_steer_fraction <= 1.0))
      return fail("planned_steer_fraction must be in (0, 1]");
    if (!blend.valid()) return fail("blend options invalid");
    if (!pos(kinematic_relaxation_s)) return fail("kinematic_relaxation_s must be > 0");
    if (sqp_iterations < 1 || sqp_iterations > 200) return fail("sqp_iterations must be in [1, 200]");
    if (cold_start_sqp_iterations < 1 || cold_start_sqp_iterations > 200)
      return fail("cold_start_sqp_iterations must be in [1, 200]");
    if (qp_max_iterations < 1 || qp_max_iterations > 500) return fail("qp_max_iterations must be in [1, 500]");
    if (!pos(sqp_tolerance) || !pos(qp_tolerance) || !nonneg(regularisation))
      return fail("tolerances must be > 0 and regularisation >= 0");
    return true;
  }
};

}  // namespace fsd::control
