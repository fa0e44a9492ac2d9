// SPDX-License-Identifier: MIT
#pragma once
// Glue between the simulator and the MPC (fsd::control never includes fsd::sim). The MPC drives on the true state and the true centerline
// (resampled every 2 m into the spline fsd::planning provides): the reference the full
// autonomous stack is compared with. It solves every MPC stage (dt_s) and holds the
// command in between; solve times and failures are collected for summary.json.
#include <algorithm>
#include <cmath>
#include <vector>

#include "fsd/control/rti_solver.hpp"
#include "fsd/sim/driver.hpp"
#include "fsd/sim/reference_path.hpp"

namespace fsd::closed_loop {

struct ControlStats {
  std::vector<double> solve_ms;
  int failures = 0;  ///< solves that were not usable (the last command was held)
  int qp_iterations_max = 0;
  long qp_iterations_sum = 0;
  int max_iteration_solves = 0;  ///< solves whose last QP ended above its tolerance (command still used)
  double median_ms() const {
    if (solve_ms.empty()) return 0.0;
    std::vector<double> v = solve_ms;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
  double max_ms() const { return solve_ms.empty() ? 0.0 : *std::max_element(solve_ms.begin(), solve_ms.end()); }
};

/// The centerline of the simulator's path as the MPC's spline.
inline Expected<planning::CenterlineSpline> spline_of(const sim::ReferencePath& path, double spacing_m = 2.0) {
  std::vector<Eigen::Vector2d> pts;
  const double L = path.length_m();
  const int n = std::max(3, static_cast<int>(std::round(L / spacing_m)));
  const int count = path.closed() ? n : n + 1;
  for (int i = 0; i < count; ++i) pts.push_back(path.point_at(L * i / n));
  return planning::CenterlineSpline::fit(pts, path.closed());
}

class MpcDriver {
 public:
  /// The solver copies `spline`; swap it later with set_centerline().
  static Expected<MpcDriver> create(const planning::CenterlineSpline& spline, const VehicleParams& p,
                                    const control::MpcOptions& o = {}) {
    auto s = control::RtiMpcSolver::create(p, o, spline);
    if (!s) return s.error();
    return MpcDriver(std::move(*s), p, o);
  }

  sim::VehicleCommand step(const sim::DriverInput& in) noexcept {
    if (next_solve_t_ < 0.0 || in.t_s + 1e-9 >= next_solve_t_) {
      next_solve_t_ = (next_solve_t_ < 0.0 ? in.t_s : next_solve_t_) + dt_;
      control::MpcMeasurement m;
      m.state << in.truth.pose.x, in.truth.pose.y, in.truth.pose.yaw, std::max(in.truth.velocity_mps.x(), 0.0),
          in.truth.velocity_mps.y(), in.truth.yaw_rate_radps;
      m.steer_rad = in.truth.steer_rad;
      m.force_N = cmd_.force_N;
      if (stopping_) (void)solver_.set_speed_limit(std::max(0.0, m.state[kVx] - kStopSpeedStep_mps));
      const control::MpcSolution sol = solver_.solve(m);
      if (stats_.solve_ms.size() < stats_.solve_ms.capacity()) stats_.solve_ms.push_back(sol.solve_time_ms);
      if (!sol.usable()) ++stats_.failures;
      stats_.qp_iterations_max = std::max(stats_.qp_iterations_max, sol.qp_iterations);
      stats_.qp_iterations_sum += sol.qp_iterations;
      if (!(sol.kkt_residual <= qp_tolerance_)) ++stats_.max_iteration_solves;
      cmd_.steer_rad = sol.steer_cmd_rad;
      cmd_.force_N = sol.force_cmd_N;
      last_ = sol;
    }
    sim::VehicleCommand out = cmd_;
    if (stopping_) {
      // Near rest the driver holds the car (the soft speed row leaves a creep).
      const double v = std::max(0.0, in.truth.velocity_mps.x());
      if (v < 0.5) out.force_N = -p_.mass_kg * 6.0;
    }
    return out;
  }
  /// End of the run: the MPC keeps racing (progress reward, lane, friction ellipse) under a
  /// soft speed limit set kStopSpeedStep_mps below the measured speed at every solve, so
  /// it brakes as hard as the friction ellipse allows and plans for the braking it gets.
  /// The step must be large enough that the plan keeps braking beyond stage 1, and small
  /// enough that the one slack of the soft rows (which also relaxes the lane) stays small
  /// (docs/decisions/control.md: the alternatives that failed).
  void request_stop() noexcept { stopping_ = true; }
  static constexpr double kStopSpeedStep_mps = 1.0;  ///< per 50 ms solve
  /// Swaps the centerline while driving (RtiMpcSolver::set_centerline: same rules).
  Status set_centerline(const planning::CenterlineSpline& s) { return solver_.set_centerline(s); }

  const ControlStats& stats() const noexcept { return stats_; }
  const control::MpcSolution& last() const noexcept { return last_; }
  control::RtiMpcSolver& solver() noexcept { return solver_; }

 private:
  MpcDriver(control::RtiMpcSolver s, const VehicleParams& p, const control::MpcOptions& o)
      : solver_(std::move(s)), p_(p), dt_(o.dt_s), qp_tolerance_(o.qp_tolerance) {
    stats_.solve_ms.reserve(200000);  // ~2.7 h at 20 Hz: no allocation while driving
  }
  control::RtiMpcSolver solver_;
  VehicleParams p_;
  double dt_;
  double qp_tolerance_;
  double next_solve_t_ = -1.0;
  sim::VehicleCommand cmd_{};
  control::MpcSolution last_{};
  ControlStats stats_;
  bool stopping_ = false;
};

}  // namespace fsd::closed_loop
