// SPDX-License-Identifier: MIT
#pragma once
// RacingMpc: the MPC as the stack drives it — on the frozen map's centerline in the racing
// laps, on the hard-coded path in the path missions. It solves at the MPC's own rate (the
// last command is held in between), takes the degraded-sensor speed limit, brakes under
// its own plan at the end of a mission (a speed limit just below the measured speed: a
// braking force forced on top of a racing plan knocks cones), and counts failures.
// A car held at a standstill while racing gets a cold-started MPC (last line of defence:
// a warm-started one-iteration solve can keep a standstill plan for as long as it stands).
// On a gate path the lane row's bounds come from the cones the path drove between
// (control::LaneBoundsProfile): the whole swept outline of the car keeps lane.margin_m
// from the cone lines, however wide or off-centre the lane is; without them the CG keeps
// within MpcOptions::lane_half_width_m of the centerline.
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "fsd/control/rti_solver.hpp"
#include "fsd/core/assert.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/estimation/vehicle_ekf.hpp"
#include "fsd/mission/racing_mpc_options.hpp"
#include "fsd/planning/centerline_spline.hpp"
#include "fsd/planning/gate_path_boundaries.hpp"

namespace fsd::mission {

class RacingMpc {
 public:
  struct Inputs {
    double t_s = 0.0;
    Pose2d pose{};                       ///< the stack's pose
    const estimation::VehicleEstimate* estimate = nullptr;  ///< velocities
    double steer_rad = 0.0;              ///< measured steering angle
    double speed_limit_mps = 1e9;        ///< degraded-sensor limit
    bool stopping = false;               ///< the mission is over: brake to a standstill
    double stop_floor_mps = 0.0;         ///< while stopping, the speed limit stays at least this
    bool racing = false;                 ///< racing (not stopping): a cold start is allowed
    double progress_time_s = 0.0;        ///< when the car last made progress
  };
  struct Tick {
    bool solved = false;   ///< a solve ran this step
    bool usable = true;    ///< its command is usable
    double solve_s = 0.0;  ///< its run time (restart included) [s]
  };

  /// Invalid options are an error naming the field.
  static Expected<RacingMpc> create(const RacingMpcOptions& o) {
    std::string why;
    if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "RacingMpcOptions: " + why);
    return RacingMpc(o);
  }
  /// `o` must be valid (FSD_ASSERT; AutonomousSystem builds the part from options it has
  /// checked). For other options use create(), which says what is wrong.
  explicit RacingMpc(const RacingMpcOptions& o = {}) : o_(o) {
    FSD_ASSERT(o.valid(nullptr), "invalid RacingMpcOptions (use RacingMpc::create to get the reason)");
  }

  /// Creates the solver on `path` (allocates; once per mission), with the lane row's
  /// bounds from `cones` (the cone lines of the gate path `path` was fitted to) when
  /// lane_from_cones is set. Errors: the solver's, or the lane's (too few cones a side).
  Status start(const VehicleParams& car, const control::MpcOptions& mpc, const planning::CenterlineSpline& path,
               const planning::GatePathBoundaries* cones = nullptr) {
    auto s = control::RtiMpcSolver::create(car, mpc, path);
    if (!s) return s.error();
    if (o_.lane_from_cones && cones)
      if (Status st = s->set_lane_bounds(cones->left, cones->right, o_.lane); !st.ok()) return st;
    solver_.emplace(std::move(*s));
    dt_s_ = mpc.dt_s;
    max_speed_mps_ = mpc.max_speed_mps;
    return Status::ok_status();
  }
  bool active() const noexcept { return solver_.has_value(); }

  /// Every control step; solves when the MPC's period is due.
  Tick step(const Inputs& in) noexcept {
    Tick tick;
    if (!(in.t_s + 1e-9 >= next_t_)) return tick;
    next_t_ = (next_t_ < 0.0 ? in.t_s : next_t_) + dt_s_;
    const estimation::VehicleEstimate& e = *in.estimate;
    control::MpcMeasurement m;
    m.state << in.pose.x, in.pose.y, in.pose.yaw, std::max(e.vx_mps(), 0.0), e.vy_mps(), e.yaw_rate_radps();
    if (in.stopping)
      (void)solver_->set_speed_limit(std::max(in.stop_floor_mps, std::max(0.0, e.vx_mps() - o_.stop_speed_margin_mps)));
    else if (in.speed_limit_mps != limit_) {
      limit_ = in.speed_limit_mps;
      (void)solver_->set_speed_limit(std::min(limit_, max_speed_mps_));
    }
    m.steer_rad = in.steer_rad;
    m.force_N = force_;
    if (restart_due(in, e.vx_mps())) {
      solver_->reset();
      ++restarts_;
      last_restart_t_ = in.t_s;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const control::MpcSolution sol = solver_->solve(m);
    tick.solved = true;
    tick.usable = sol.usable();
    tick.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!tick.usable) {
      ++failures_total_;
      ++failures_in_row_;
    } else {
      failures_in_row_ = 0;
      steer_ = sol.steer_cmd_rad;
      force_ = sol.force_cmd_N;
    }
    return tick;
  }
  /// The command to hold (the mapping lap's last one before the MPC takes over).
  void hold(double steer_rad, double force_N) noexcept {
    steer_ = steer_rad;
    force_ = force_N;
  }
  double steer_rad() const noexcept { return steer_; }
  double force_N() const noexcept { return force_; }
  int failures_in_row() const noexcept { return failures_in_row_; }
  int failures() const noexcept { return failures_total_; }
  int restarts() const noexcept { return restarts_; }
  const std::optional<control::RtiMpcSolver>& solver() const noexcept { return solver_; }

 private:
  bool restart_due(const Inputs& in, double vx) const noexcept {
    const double after = o_.restart_after_s;
    return in.racing && after > 0.0 && vx < o_.restart_below_mps && in.t_s - in.progress_time_s >= after &&
           in.t_s - last_restart_t_ >= after;
  }

  RacingMpcOptions o_;
  std::optional<control::RtiMpcSolver> solver_;
  double dt_s_ = 0.05, max_speed_mps_ = 1e9;
  double next_t_ = -1.0, limit_ = 1e9;
  double steer_ = 0.0, force_ = 0.0;
  int failures_in_row_ = 0, failures_total_ = 0, restarts_ = 0;
  double last_restart_t_ = -1e9;
};

}  // namespace fsd::mission
