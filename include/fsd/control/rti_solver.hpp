#pragma once
// The fast backend: real-time-iteration SQP (Diehl et al.). Every control step the
// previous solution is shifted by one stage, the OCP is linearised once around it (Jet
// Jacobians, Gauss-Newton cost) and one convex QP is solved by the Riccati interior point;
// sqp_iterations > 1 repeats linearise + QP (the tests run it to convergence to compare
// with the NLopt reference). No allocation after construction; solve() is noexcept.
#include <chrono>
#include <cmath>
#include <string>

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

  /// The spline must outlive the solver.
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
      for (auto& x : traj_.x) {
        x[sX] += d.x();
        x[sY] += d.y();
      }
    }
    ocp_.set_origin(pos);
    const double p0 = measured_progress(ocp_.spline(), pos, initialised_, traj_.x[0][sP]);
    const OcpX<double> x0 = ocp_start(ocp_, m, p0);
    if (!initialised_) initial_guess(ocp_, x0, traj_);
    sol.progress_m = p0;
    const MpcOptions& o = ocp_.options();
    const int H = o.horizon;
    bool converged = false;
    for (int it = 0; it < o.sqp_iterations; ++it) {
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
    sol.status = (converged || o.sqp_iterations <= 2) ? MpcStatus::solved : MpcStatus::max_iterations;
    last_steer_ = sol.steer_cmd_rad = traj_.x[1][sSteer];
    last_force_ = sol.force_cmd_N = 1000.0 * traj_.x[1][sForce];
    sol.solve_time_ms = elapsed_ms(t0);
    return sol;
  }

  /// Linearisation alone (what the benchmark times separately).
  void linearise() noexcept {
    const int H = ocp_.options().horizon;
    for (int k = 0; k < H; ++k)
      linearise_stage(ocp_, traj_.x[k], traj_.u[k], traj_.x[k + 1], k == 0, qp_.stage(k));
    linearise_terminal(ocp_, traj_.x[H], qp_.terminal_Q(), qp_.terminal_q());
  }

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
      : ocp_(p, o, &s), qp_(o.horizon) {
    traj_.resize(o.horizon);
  }
  static double elapsed_ms(std::chrono::steady_clock::time_point t0) noexcept {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

  Ocp ocp_;
  Qp qp_;
  Trajectory traj_;
  bool initialised_ = false;
  bool skip_shift_ = false;
  QpResult last_qp_{};
  double last_steer_ = 0.0, last_force_ = 0.0, last_step_ = 0.0;
};

}  // namespace fsd::control
