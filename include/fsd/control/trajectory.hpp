// SPDX-License-Identifier: MIT
#pragma once
// A state/input trajectory of the OCP, its cost and constraint violation, the initial
// guess and the shift warm start; shared by both backends.
#include <algorithm>
#include <cmath>
#include <vector>

#include "fsd/control/mpc_solution.hpp"
#include "fsd/control/ocp.hpp"
#include "fsd/control/pure_pursuit.hpp"
#include "fsd/core/angle.hpp"
#include "fsd/models/resistance.hpp"

namespace fsd::control {

struct Trajectory {
  std::vector<OcpX<double>> x;  ///< H + 1 states
  std::vector<OcpU<double>> u;  ///< H inputs
  void resize(int h) {
    x.assign(static_cast<std::size_t>(h) + 1, OcpX<double>::Zero());
    u.assign(static_cast<std::size_t>(h), OcpU<double>::Zero());
  }
  int horizon() const noexcept { return static_cast<int>(u.size()); }
};

/// OCP start state from a measurement (origin at the car, force in kN, input states
/// clamped into their bounds) with progress p.
inline OcpX<double> ocp_start(const Ocp& ocp, const MpcMeasurement& m, double p) noexcept {
  OcpX<double> x;
  x << 0.0, 0.0, m.state[kYaw], m.state[kVx], m.state[kVy], m.state[kYawRate],
      std::clamp(m.steer_rad, -ocp.bounds().steer_max, ocp.bounds().steer_max),
      std::clamp(m.force_N / 1000.0, ocp.bounds().force_min_kN, ocp.bounds().force_max_kN), p;
  return x;
}

/// Rolls the inputs out from x[0] (single shooting).
inline void rollout(const Ocp& ocp, Trajectory& t) noexcept {
  for (int k = 0; k < t.horizon(); ++k) t.x[k + 1] = ocp.step<double>(t.x[k], t.u[k]);
}

/// Cold start: the model rolled out under a simple tracking law, so the first SQP starts
/// from a dynamically consistent trajectory that stays on the centerline. Steering: pure
/// pursuit of the centerline point a speed-dependent distance ahead, within the plan's
/// steering bound and the steering-rate bound. Force: towards the resistance at the start
/// speed (holding it), within the force-rate bound. Progress: the rolled-out position
/// projected onto the centerline. A guess that holds the start steering rolls off
/// the lane whenever the car starts with some steering at speed, and SQP steps from there
/// can end in a plan that weaves and brakes to a standstill (docs/decisions/control.md).
inline void initial_guess(const Ocp& ocp, const OcpX<double>& x0, Trajectory& t) noexcept {
  const OcpBounds& b = ocp.bounds();
  const VehicleParams& vp = ocp.params();
  const planning::CenterlineSpline& sp = ocp.spline();
  const double dt = ocp.options().dt_s, wheelbase = vp.wheelbase_m();
  const double force_kN = 1e-3 * resistance_force(vp, std::max(x0[sVx], 0.0));  // holds the start speed
  t.x[0] = x0;
  for (int k = 0; k < t.horizon(); ++k) {
    const OcpX<double>& x = t.x[k];
    const double v = std::max(x[sVx], 0.0);
    const double lookahead = std::clamp(0.5 * v, 3.0, 10.0);
    const Eigen::Vector2d pos = Eigen::Vector2d(x[sX], x[sY]) + ocp.origin();
    const Eigen::Vector2d d = sp.position(x[sP] + lookahead) - pos;
    const double alpha = angle_diff(std::atan2(d.y(), d.x()), x[sYaw]);
    const double steer_max = k >= 1 ? b.planned_steer_max : b.steer_max;  // the bound of x[k + 1]
    const double steer = std::clamp(pure_pursuit_steer(wheelbase, alpha, d.norm()), -steer_max, steer_max);
    OcpU<double>& u = t.u[k];
    u[uSteerRate] = std::clamp((steer - x[sSteer]) / dt, -b.steer_rate_max, b.steer_rate_max);
    u[uForceRate] = std::clamp(force_kN - x[sForce], -b.force_step_kN, b.force_step_kN);
    u[uProgress] = 0.0;
    u[uSlack] = 0.0;
    t.x[k + 1] = ocp.step<double>(x, u);
    const Eigen::Vector2d next = Eigen::Vector2d(t.x[k + 1][sX], t.x[k + 1][sY]) + ocp.origin();
    const double p = ocp.nearest_progress(next, x[sP] + v * dt);
    u[uProgress] = std::clamp(p - x[sP], 0.0, b.progress_step_max);
    t.x[k + 1][sP] = x[sP] + u[uProgress];
  }
}

/// Warm start by shifting one stage; the last input is repeated and the state rolled out.
inline void shift(const Ocp& ocp, Trajectory& t) noexcept {
  const int h = t.horizon();
  for (int k = 0; k < h; ++k) t.x[k] = t.x[k + 1];
  for (int k = 0; k + 1 < h; ++k) t.u[k] = t.u[k + 1];
  t.u[h - 1][uSlack] = 0.0;
  t.x[h] = ocp.step<double>(t.x[h - 1], t.u[h - 1]);
}

inline double trajectory_cost(const Ocp& ocp, const Trajectory& t) noexcept {
  double c = 0.0;
  for (int k = 0; k < t.horizon(); ++k) c += ocp.stage_cost<double>(t.x[k], t.u[k]);
  return c + ocp.terminal_cost<double>(t.x[t.horizon()]);
}

/// Max of the inequality violations and the dynamics defects (scaled units).
inline double constraint_violation(const Ocp& ocp, const Trajectory& t) noexcept {
  double v = 0.0;
  for (int k = 0; k < t.horizon(); ++k) {
    v = std::max(v, ocp.constraints<double>(t.x[k], t.u[k], k).maxCoeff());
    v = std::max(v, (ocp.step<double>(t.x[k], t.u[k]) - t.x[k + 1]).cwiseAbs().maxCoeff());
  }
  return v;
}

/// Progress of the measured position near `hint` (continuous across laps on closed splines).
inline double measured_progress(const planning::CenterlineSpline& s, const Eigen::Vector2d& pos,
                                bool have_hint, double hint) noexcept {
  double p = have_hint ? s.project<double>(pos, hint, 15.0) : s.project<double>(pos);
  if (have_hint && s.closed()) p += s.length_m() * std::round((hint - p) / s.length_m());
  return p;
}

}  // namespace fsd::control
