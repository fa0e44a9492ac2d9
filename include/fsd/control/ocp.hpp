// SPDX-License-Identifier: MIT
#pragma once
// The MPC's optimal control problem (paper, "Planning and Control"), written once as
// templates on the scalar so both backends use the same equations: the fast solver
// linearises them with ceres::Jet, the NLopt reference differentiates them the same way.
//
// State x = [X, Y, yaw, vx, vy, r, delta, D, p] with the inputs carried as states (D in kN)
// and the centerline progress p; decision u = [phi (steer rate), dD (kN per stage),
// dp (m per stage), S (slack)]. Scaling: X, Y are relative to an origin at the car (set per
// solve), forces are in kN, so every variable is O(1..50) and the weights are O(0.1..100);
// in SI units with the car 100 m from the map origin the Hessian of a full-size car spans
// ~10 orders of magnitude, which is what breaks public MPCC codes.
#include <ceres/jet.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "fsd/control/lane_bounds.hpp"
#include "fsd/control/mpc_options.hpp"
#include "fsd/models/blended_model.hpp"
#include "fsd/models/integrators.hpp"
#include "fsd/planning/centerline_spline.hpp"

namespace fsd::control {

inline constexpr int kNx = 9;
inline constexpr int kNu = 4;
/// Inequality rows per stage (see Ocp::constraints).
inline constexpr int kNc = 16;
enum OcpState : int { sX = 0, sY, sYaw, sVx, sVy, sR, sSteer, sForce, sP };
enum OcpInput : int { uSteerRate = 0, uForceRate, uProgress, uSlack };

template <typename T>
using OcpX = Eigen::Matrix<T, kNx, 1>;
template <typename T>
using OcpU = Eigen::Matrix<T, kNu, 1>;
template <typename T>
using OcpC = Eigen::Matrix<T, kNc, 1>;

/// Derived bounds of the OCP in its own (scaled) units.
struct OcpBounds {
  double steer_max = 0.6, steer_rate_max = 3.0;
  double planned_steer_max = 0.6;  ///< steer bound from stage 2 on (MpcOptions::planned_steer_fraction)
  double force_max_kN = 2.6, force_min_kN = -6.3, force_step_kN = 2.0;
  double progress_step_max = 2.0;
};

class Ocp {
 public:
  Ocp() = default;
  Ocp(const VehicleParams& p, const MpcOptions& o, const planning::CenterlineSpline* spline)
      : params_(p), opt_(o), spline_(spline) {
    b_.steer_max = p.max_steer_rad;
    b_.planned_steer_max = o.planned_steer_fraction * p.max_steer_rad;
    b_.steer_rate_max = p.max_steer_rate_radps();
    b_.force_max_kN = p.max_drive_force_N / 1000.0;
    b_.force_min_kN = -(p.max_brake_force_N + p.max_recuperation_force_N) / 1000.0;
    b_.force_step_kN = o.max_force_rate_kNps * o.dt_s;
    b_.progress_step_max = o.max_progress_step_m;
    model_.params = p;
    model_.blend = o.blend;
    model_.kinematic_relaxation_s = o.kinematic_relaxation_s;
  }

  const MpcOptions& options() const noexcept { return opt_; }
  const VehicleParams& params() const noexcept { return params_; }
  const OcpBounds& bounds() const noexcept { return b_; }
  const planning::CenterlineSpline& spline() const noexcept { return *spline_; }
  void set_origin(const Eigen::Vector2d& o) noexcept { origin_ = o; }
  /// Points the OCP at another centerline (the caller keeps it alive).
  void set_spline(const planning::CenterlineSpline* s) noexcept { spline_ = s; }
  /// Per-stage lane bounds from the cones (the caller keeps them alive and built on the
  /// current spline); null or empty: |offset| <= lane_half_width_m.
  void set_lane_bounds(const LaneBoundsProfile* b) noexcept { lane_bounds_ = b; }
  bool has_lane_bounds() const noexcept { return lane_bounds_ && !lane_bounds_->empty(); }
  /// Changes the soft speed limit vx <= v + S (the end-of-run braking lowers it step by
  /// step, see MpcDriver::request_stop).
  void set_max_speed(double v_mps) noexcept { opt_.max_speed_mps = v_mps; }
  const Eigen::Vector2d& origin() const noexcept { return origin_; }

  /// Vehicle part of the discrete dynamics: RK4 of the blended model over dt with the
  /// steering angle and force held. T is double or a Jet.
  template <typename T>
  VehicleState<T> vehicle_step(const VehicleState<T>& v, const T& steer, const T& force_kN) const {
    BlendedModel<T> m;
    m.params = params_;
    m.blend = opt_.blend;
    m.kinematic_relaxation_s = opt_.kinematic_relaxation_s;
    VehicleInput<T> in;
    in << steer, force_kN * T(1000.0);
    const T h(opt_.dt_s / opt_.rk4_substeps);
    VehicleState<T> x = v;
    for (int i = 0; i < opt_.rk4_substeps; ++i) x = rk4_step(m, x, in, h);
    return x;
  }

  template <typename T>
  OcpX<T> step(const OcpX<T>& x, const OcpU<T>& u) const {
    OcpX<T> n;
    const VehicleState<T> v = vehicle_step<T>(x.template head<6>(), x[sSteer], x[sForce]);
    n.template head<6>() = v;
    n[sSteer] = x[sSteer] + T(opt_.dt_s) * u[uSteerRate];
    n[sForce] = x[sForce] + u[uForceRate];
    n[sP] = x[sP] + u[uProgress];
    return n;
  }

  /// Residual whose squared norm is d: car position minus the centerline point at p.
  template <typename T>
  Eigen::Matrix<T, 2, 1> contour_residual(const T& X, const T& Y, const T& p) const {
    const Eigen::Matrix<T, 2, 1> c = spline_->position(p);
    return {X + T(origin_.x()) - c.x(), Y + T(origin_.y()) - c.y()};
  }
  /// Signed lateral offset from the centerline at p (left positive).
  template <typename T>
  T lateral_offset(const T& X, const T& Y, const T& p) const {
    const Eigen::Matrix<T, 2, 1> q(X + T(origin_.x()), Y + T(origin_.y()));
    return spline_->lateral_offset(q, p);
  }
  /// Signed lateral offset from the centerline at the point nearest to (X, Y), searched
  /// within kLaneWindow of the plan's progress p (left positive). The lane row uses this
  /// and not the offset at p itself: at the nearest point the gradient is the unit normal
  /// whatever the lag, so the linearised lane is a pair of half-planes in (X, Y). The
  /// offset measured at p instead depends on p through the curvature times the lag; at a
  /// 4.5 m hairpin a plan whose p runs 1-2 m ahead of the car sees a lane that slides
  /// sideways with p, and the QP traded lane violation against progress (the car was
  /// planned off the lane and stopped there). p is only the hint, so the search follows
  /// the plan on self-crossing paths (skidpad) and never jumps to the other hairpin leg.
  template <typename T>
  T lane_offset(const T& X, const T& Y, const T& p) const {
    const Eigen::Matrix<T, 2, 1> q(X + T(origin_.x()), Y + T(origin_.y()));
    const Eigen::Vector2d qd(planning::detail::scalar_part(q.x()), planning::detail::scalar_part(q.y()));
    // The nearest point is held fixed: its derivative only moves the foot point along the
    // tangent, which does not change the offset to first order (the envelope property).
    return spline_->lateral_offset(q, T(nearest_progress(qd, planning::detail::scalar_part(p))));
  }
  /// The lane row at (X, Y) with progress hint p: the offset e (lane_offset) and the bounds
  /// -right <= e <= left, lane_half_width_m each or the per-stage bounds at the nearest
  /// point. Like the offset, the bounds are held at that point and extended along its
  /// tangent by their slope, so the Jet part carries d bound / d(X, Y).
  template <typename T>
  void lane_limits(const T& X, const T& Y, const T& p, T& e, T& left, T& right) const {
    using planning::detail::scalar_part;
    const double xd = scalar_part(X), yd = scalar_part(Y);
    const double s = nearest_progress(Eigen::Vector2d(xd + origin_.x(), yd + origin_.y()), scalar_part(p));
    const Eigen::Matrix<T, 2, 1> q(X + T(origin_.x()), Y + T(origin_.y()));
    e = spline_->lateral_offset(q, T(s));
    if (!has_lane_bounds()) {
      left = right = T(opt_.lane_half_width_m);
      return;
    }
    const LaneBounds b = lane_bounds_->at(s);
    const Eigen::Vector2d t = spline_->derivative(s).normalized();
    const T along = T(t.x()) * (X - T(xd)) + T(t.y()) * (Y - T(yd));
    left = T(b.left_m) + T(b.dleft_per_m) * along;
    right = T(b.right_m) + T(b.dright_per_m) * along;
  }
  /// Progress of the centerline point nearest to q within kLaneWindow_m of `hint`:
  /// safeguarded Newton on (P(s) - q) . P'(s) = 0 from the hint. The safeguards matter: at
  /// the centre of curvature of a hairpin the Newton derivative vanishes, and the spline's
  /// own unclamped refinement jumped there by hundreds of metres (the lane row of the last
  /// stages then showed violations of ~200 m and the QP stalled at its iteration cap).
  double nearest_progress(const Eigen::Vector2d& q, double hint) const noexcept {
    double s = hint;
    for (int it = 0; it < 6; ++it) {
      const Eigen::Vector2d r = spline_->position(s) - q;
      const Eigen::Vector2d d1 = spline_->derivative(s);
      const double f = r.dot(d1);
      const double g = d1.squaredNorm();
      const double fp = std::max(g + r.dot(spline_->curvature(s) * g * Eigen::Vector2d(-d1.y(), d1.x()) /
                                               std::sqrt(g)), 0.3 * g);
      const double step = std::clamp(f / fp, -1.0, 1.0);
      s = std::clamp(s - step, hint - kLaneWindow_m, hint + kLaneWindow_m);
      if (std::abs(step) < 1e-6) break;
    }
    return s;
  }
  static constexpr double kLaneWindow_m = 3.0;

  /// Friction ellipse use ((D/m)^2 + (vx r)^2) / grip(vx)^2, grip = mu (g + downforce/m).
  template <typename T>
  T friction_use(const T& vx, const T& r, const T& force_kN) const {
    const VehicleParams& p = params_;
    const double mu = p.friction_scale * std::min(p.tire_front.D, p.tire_rear.D);
    const T grip = T(mu) * (T(p.gravity_mps2) +
                            T(0.5 * p.air_density_kgpm3 * p.downforce_area_m2 / p.mass_kg) * vx * vx);
    const T ax = force_kN * T(1000.0 / p.mass_kg);
    const T ay = vx * r;
    return (ax * ax + ay * ay) / (grip * grip);
  }

  /// Stage cost l(x, u) (exact, not the Gauss-Newton model).
  template <typename T>
  T stage_cost(const OcpX<T>& x, const OcpU<T>& u) const {
    const auto rc = contour_residual(x[sX], x[sY], x[sP]);
    return T(opt_.q_contour) * rc.squaredNorm() - T(opt_.q_speed) * x[sVx] +
           T(opt_.q_yaw_rate) * x[sR] * x[sR] + T(opt_.q_steer_rate) * u[uSteerRate] * u[uSteerRate] +
           T(opt_.q_force_rate) * u[uForceRate] * u[uForceRate] - T(opt_.q_progress) * u[uProgress] +
           T(opt_.q_slack) * u[uSlack] * u[uSlack] + T(opt_.q_slack_linear) * u[uSlack];
  }
  template <typename T>
  T terminal_cost(const OcpX<T>& x) const {
    const auto rc = contour_residual(x[sX], x[sY], x[sP]);
    return T(opt_.q_contour) * rc.squaredNorm() - T(opt_.q_speed) * x[sVx] +
           T(opt_.q_yaw_rate) * x[sR] * x[sR];
  }

  /// Stage inequalities c(x, u) <= 0 at stage `stage`. Rows 0-6 bound u, 7-10 bound the
  /// input states (dropped at stage 0, where x is the measured state; the steering to full
  /// lock at stage 1, the command, and to planned_steer_max from stage 2 on), 11-15 are
  /// soft: lane, friction ellipse, speed and no reversing, each relaxed by the slack S so
  /// an infeasible start stays solvable.
  template <typename T>
  OcpC<T> constraints(const OcpX<T>& x, const OcpU<T>& u, int stage) const {
    OcpC<T> c;
    const T big(-1e3);
    c[0] = u[uSteerRate] - T(b_.steer_rate_max);
    c[1] = -u[uSteerRate] - T(b_.steer_rate_max);
    c[2] = u[uForceRate] - T(b_.force_step_kN);
    c[3] = -u[uForceRate] - T(b_.force_step_kN);
    c[4] = u[uProgress] - T(b_.progress_step_max);
    c[5] = -u[uProgress];
    c[6] = -u[uSlack];
    if (stage == 0) {
      c[7] = c[8] = c[9] = c[10] = big;
    } else {
      const T steer_max(stage == 1 ? b_.steer_max : b_.planned_steer_max);
      c[7] = x[sSteer] - steer_max;
      c[8] = -x[sSteer] - steer_max;
      c[9] = x[sForce] - T(b_.force_max_kN);
      c[10] = -x[sForce] + T(b_.force_min_kN);
    }
    T e, left, right;
    lane_limits(x[sX], x[sY], x[sP], e, left, right);
    c[11] = e - left - u[uSlack];
    c[12] = -e - right - u[uSlack];
    c[13] = friction_use(x[sVx], x[sR], x[sForce]) - T(opt_.grip_margin * opt_.grip_margin) - u[uSlack];
    c[14] = x[sVx] - T(opt_.max_speed_mps) - u[uSlack];
    // vx >= 0: the model would reverse under a brake force at standstill, the car cannot
    // (brakes only stop it). Without this row, plans near a standstill backed up to reach
    // the lane and the real car, braking, stayed where it was ("stopped on track").
    c[15] = -x[sVx] - u[uSlack];
    return c;
  }

 private:
  VehicleParams params_{};
  MpcOptions opt_{};
  const planning::CenterlineSpline* spline_ = nullptr;
  const LaneBoundsProfile* lane_bounds_ = nullptr;
  OcpBounds b_{};
  BlendedModel<double> model_{};
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
};

}  // namespace fsd::control
