// SPDX-License-Identifier: MIT
#pragma once
// The fast backend: real-time-iteration SQP (Diehl et al.). Every control step the
// previous solution is shifted by one stage, the OCP is linearised once around it (Jet
// Jacobians, Gauss-Newton cost) and one convex QP is solved by the Riccati interior point;
// sqp_iterations > 1 repeats linearise + QP (the tests run it to convergence to compare
// with the NLopt reference). No allocation after construction; solve() is noexcept.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fsd/control/linearise.hpp"
#include "fsd/control/mpc_solution.hpp"
#include "fsd/control/ocp.hpp"
#include "fsd/control/riccati_qp.hpp"
#include "fsd/control/trajectory.hpp"
#include "fsd/core/status.hpp"

namespace fsd::control {

class RtiMpcSolver {
 public:
  using Qp = RiccatiIpQp<kNx, kNu, kNc>;

  /// The solver keeps its own copy of the spline (see set_centerline).
  static Expected<RtiMpcSolver> create(const VehicleParams& params, const MpcOptions& options,
                                       const planning::CenterlineSpline& spline) {
    std::string why;
    if (!params.valid(&why)) return Status(StatusCode::invalid_argument, "vehicle: " + why);
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "mpc: " + why);
    if (spline.empty()) return Status(StatusCode::invalid_argument, "centerline spline is empty");
    return RtiMpcSolver(params, options, spline);
  }

  /// One control step. `m` is the measured state; the command is in the solution.
  MpcSolution solve(const MpcMeasurement& m) noexcept {
    const auto t0 = std::chrono::steady_clock::now();
    MpcSolution sol;
    sol.steer_cmd_rad = last_steer_;
    sol.force_cmd_N = last_force_;
    if (!m.state.allFinite() || !std::isfinite(m.steer_rad) || !std::isfinite(m.force_N)) {
      sol.status = MpcStatus::bad_input;
      sol.solve_time_ms = elapsed_ms(t0);
      return sol;
    }
    const Eigen::Vector2d pos(m.state[kX], m.state[kY]);
    if (initialised_) {
      if (!skip_shift_) shift(ocp_, traj_);
      skip_shift_ = false;
      const Eigen::Vector2d d = ocp_.origin() - pos;
      // The measured yaw is wrapped to (-pi, pi], the plan's is continuous: move the plan
      // by whole turns next to the measurement. Without this, dx0 had a 2 pi yaw error
      // each time the car crossed heading pi, the QP start rolled out a trajectory rotated
      // by a full turn (lane rows violated by ~200 m), the QP stopped at its iteration cap
      // far from a solution and its garbage plan was driven.
      const double turns = std::round((traj_.x[0][sYaw] - m.state[kYaw]) / (2.0 * M_PI));
      for (auto& x : traj_.x) {
        x[sX] += d.x();
        x[sY] += d.y();
        x[sYaw] -= turns * 2.0 * M_PI;
      }
    }
    ocp_.set_origin(pos);
    const double p0 = measured_progress(ocp_.spline(), pos, initialised_, traj_.x[0][sP]);
    const OcpX<double> x0 = ocp_start(ocp_, m, p0);
    const MpcOptions& o = ocp_.options();
    const int iterations = initialised_ ? o.sqp_iterations : std::max(o.sqp_iterations, o.cold_start_sqp_iterations);
    if (!initialised_) initial_guess(ocp_, x0, traj_);
    sol.progress_m = p0;
    const int H = o.horizon;
    bool converged = false;
    for (int it = 0; it < iterations; ++it) {
      linearise();
      const QpResult qr = qp_.solve(H, x0 - traj_.x[0], o.qp_max_iterations, o.qp_tolerance);
      sol.qp_iterations += qr.iterations;
      last_qp_ = qr;
      sol.kkt_residual = qr.kkt_residual;
      sol.iterations = it + 1;
      if (qr.status == QpStatus::not_convex || qr.status == QpStatus::numerical_error) {
        initialised_ = false;
        sol.status = MpcStatus::solver_failure;
        sol.solve_time_ms = elapsed_ms(t0);
        return sol;
      }
      double step = 0.0;
      for (int k = 0; k <= H; ++k) {
        traj_.x[k] += qp_.x(k);
        step = std::max(step, qp_.x(k).cwiseAbs().maxCoeff());
      }
      for (int k = 0; k < H; ++k) {
        traj_.u[k] += qp_.u(k);
        step = std::max(step, qp_.u(k).cwiseAbs().maxCoeff());
      }
      last_step_ = step;
      if (step < o.sqp_tolerance) {
        converged = true;
        break;
      }
    }
    initialised_ = true;
    sol.cost = trajectory_cost(ocp_, traj_);
    sol.constraint_violation = constraint_violation(ocp_, traj_);
    if (!std::isfinite(sol.cost) || !traj_.x[1].allFinite()) {
      initialised_ = false;
      sol.status = MpcStatus::solver_failure;
      sol.solve_time_ms = elapsed_ms(t0);
      return sol;
    }
    sol.status = (converged || iterations <= 2) ? MpcStatus::solved : MpcStatus::max_iterations;
    last_steer_ = sol.steer_cmd_rad = traj_.x[1][sSteer];
    last_force_ = sol.force_cmd_N = 1000.0 * traj_.x[1][sForce];
    sol.solve_time_ms = elapsed_ms(t0);
    return sol;
  }

  /// Linearisation alone (what the benchmark times separately).
  void linearise() noexcept {
    const int H = ocp_.options().horizon;
    for (int k = 0; k < H; ++k)
      linearise_stage(ocp_, traj_.x[k], traj_.u[k], traj_.x[k + 1], k, qp_.stage(k));
    linearise_terminal(ocp_, traj_.x[H], qp_.terminal_Q(), qp_.terminal_q());
  }

  /// Swaps the centerline while driving (local planner every ~100 ms during mapping, the
  /// closed full-map spline after lap 1). The warm start is kept: the progress of every
  /// stage is re-projected onto the new spline (the foot point P_old(p_k) of the plan is
  /// projected, the first one globally, the next ones from the previous stage's progress
  /// plus the old progress step), so the plan's lag and lateral structure survive and an
  /// identical spline with another arc-length origin gives the same command.
  /// Allocation rule: the solver holds its own copy of the spline; copying into it does
  /// not allocate when the new spline has no more points than the largest one the solver
  /// has held (the one given to create() or to reserve_centerline()). Otherwise the copy
  /// grows once (so this is not noexcept). An empty spline is rejected and the current one
  /// kept.
  Status set_centerline(const planning::CenterlineSpline& s) {
    if (s.empty()) return Status(StatusCode::invalid_argument, "set_centerline: the spline is empty");
    const int H = ocp_.options().horizon;
    if (initialised_) {
      // Foot points on the old spline in the world frame (the plan is origin-relative).
      for (int k = 0; k <= H; ++k) foot_[k] = spline_->position(traj_.x[k][sP]);
    }
    *spline_ = s;  // vector copy-assignment: reuses the capacity when it suffices
    ocp_.set_spline(spline_.get());
    clear_lane_bounds();  // they belong to the spline they were built on
    if (initialised_) {
      double prev_old = traj_.x[0][sP];
      double p = spline_->project<double>(foot_[0]);
      for (int k = 0; k <= H; ++k) {
        if (k > 0) {
          const double hint = p + (traj_.x[k][sP] - prev_old);
          prev_old = traj_.x[k][sP];
          p = ocp_.nearest_progress(foot_[k], hint);
          // Keep the progress monotone (the plan's progress steps are >= 0).
          p = std::max(p, traj_.x[k - 1][sP]);
        }
        traj_.x[k][sP] = p;
      }
      for (int k = 0; k < H; ++k) traj_.u[k][uProgress] = traj_.x[k + 1][sP] - traj_.x[k][sP];
    }
    return Status();
  }
  /// Grows the spline copy to hold `points` points so later set_centerline() calls with up
  /// to that many points do not allocate (set-up only: this allocates).
  Status reserve_centerline(std::size_t points) {
    if (points <= spline_->points().size()) return Status();
    std::vector<Eigen::Vector2d> ring(points);
    for (std::size_t i = 0; i < points; ++i) {
      const double a = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(points);
      ring[i] = Eigen::Vector2d(std::cos(a), std::sin(a)) * static_cast<double>(points);
    }
    auto big = planning::CenterlineSpline::fit(ring, true, 0);
    if (!big) return big.error();
    const planning::CenterlineSpline current = *spline_;
    *spline_ = *big;    // capacity: `points`
    *spline_ = current; // back to the driven spline, capacity kept
    ocp_.set_spline(spline_.get());
    return Status();
  }
  const planning::CenterlineSpline& centerline() const noexcept { return *spline_; }
  /// Soft speed limit of the plan (m/s, finite, >= 0).
  Status set_speed_limit(double v_mps) noexcept {
    if (!(std::isfinite(v_mps) && v_mps >= 0.0))
      return Status(StatusCode::invalid_argument, "set_speed_limit: must be finite and >= 0");
    ocp_.set_max_speed(v_mps);
    return Status();
  }

  /// Per-stage lane bounds from the cone lines of each side (in driving order) for the
  /// current centerline (LaneBoundsProfile; allocates: set-up only). They replace
  /// lane_half_width_m until clear_lane_bounds() or the next set_centerline(). On an error
  /// (LaneBoundsProfile::build's) the solver keeps what it had.
  Status set_lane_bounds(std::span<const Eigen::Vector2d> left_cones, std::span<const Eigen::Vector2d> right_cones,
                         const planning::RaceLaneOptions& o) {
    auto b = LaneBoundsProfile::build(*spline_, left_cones, right_cones, ocp_.params(), o);
    if (!b) return b.error();
    *lane_bounds_ = std::move(*b);
    return Status();
  }
  /// Back to lane_half_width_m on both sides.
  void clear_lane_bounds() noexcept { *lane_bounds_ = LaneBoundsProfile{}; }
  const LaneBoundsProfile& lane_bounds() const noexcept { return *lane_bounds_; }

  void reset() noexcept { initialised_ = false; }
  /// Starts the next solve from this trajectory (tests: same start as the reference).
  void set_guess(const Trajectory& t, const Eigen::Vector2d& origin) {
    traj_ = t;
    ocp_.set_origin(origin);
    initialised_ = true;
    skip_shift_ = true;
  }
  const Trajectory& trajectory() const noexcept { return traj_; }
  const Ocp& ocp() const noexcept { return ocp_; }
  Ocp& ocp() noexcept { return ocp_; }
  const Qp& qp() const noexcept { return qp_; }
  Qp& qp() noexcept { return qp_; }
  double last_step() const noexcept { return last_step_; }
  const QpResult& last_qp() const noexcept { return last_qp_; }

 private:
  RtiMpcSolver(const VehicleParams& p, const MpcOptions& o, const planning::CenterlineSpline& s)
      : spline_(std::make_unique<planning::CenterlineSpline>(s)),
        lane_bounds_(std::make_unique<LaneBoundsProfile>()),
        ocp_(p, o, spline_.get()),
        qp_(o.horizon) {
    ocp_.set_lane_bounds(lane_bounds_.get());
    traj_.resize(o.horizon);
    foot_.resize(static_cast<std::size_t>(o.horizon) + 1);
  }
  static double elapsed_ms(std::chrono::steady_clock::time_point t0) noexcept {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

  // On the heap so the Ocp's pointers survive moves of the solver.
  std::unique_ptr<planning::CenterlineSpline> spline_;
  std::unique_ptr<LaneBoundsProfile> lane_bounds_;
  Ocp ocp_;
  Qp qp_;
  std::vector<Eigen::Vector2d> foot_;  // set_centerline scratch, H + 1
  Trajectory traj_;
  bool initialised_ = false;
  bool skip_shift_ = false;
  QpResult last_qp_{};
  double last_steer_ = 0.0, last_force_ = 0.0, last_step_ = 0.0;
};

}  // namespace fsd::control
