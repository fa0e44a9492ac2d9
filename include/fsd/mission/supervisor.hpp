// SPDX-License-Identifier: MIT
#pragma once
// Supervisor: the stack's faults and its safe-stop rule. A fault (estimator invalid, SLAM
// diverged, no path, map not closed, MPC failing, no progress) stops the car: steering
// held, a constant deceleration to standstill, then the EBS (AS Emergency). The first
// fault is the cause and is kept; later ones are consequences. The no-progress watch
// catches a car held at a standstill while it should drive (stuck at a hairpin tip, a
// blocked drivetrain): it must cover stall_distance_m within stall_timeout_s.
#include <Eigen/Core>
#include <cmath>
#include <string>

#include "fsd/core/assert.hpp"
#include "fsd/core/option_check.hpp"
#include "fsd/core/status.hpp"
#include "fsd/mission/stack_io.hpp"

namespace fsd::mission {

struct SupervisorOptions {
  double estimator_timeout_s = 1.0;  ///< the EKF must be initialised this long after the car may move [s]
  double path_timeout_s = 2.0;       ///< no local path for this long is a fault [s]
  double stall_timeout_s = 5.0;      ///< while driving, the car must move stall_distance_m within this [s]
  double stall_distance_m = 1.0;     ///< [m]
  int mpc_failures_in_row = 2;       ///< this many failed MPC solves in a row are a fault
  double stop_decel_mps2 = 6.0;      ///< safe stop: constant deceleration to standstill [m/s^2]

  bool valid(std::string* why) const {
    return OptionCheck(why, "supervisor.")
        .positive("estimator_timeout_s", estimator_timeout_s)
        .positive("path_timeout_s", path_timeout_s)
        .positive("stall_timeout_s", stall_timeout_s)
        .positive("stall_distance_m", stall_distance_m)
        .require(mpc_failures_in_row >= 1, "supervisor.mpc_failures_in_row must be >= 1")
        .positive("stop_decel_mps2", stop_decel_mps2)
        .ok();
  }
};

class Supervisor {
 public:
  /// Invalid options are an error naming the field.
  static Expected<Supervisor> create(const SupervisorOptions& o) {
    std::string why;
    if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "SupervisorOptions: " + why);
    return Supervisor(o);
  }
  /// `o` must be valid (FSD_ASSERT; AutonomousSystem builds the part from options it has
  /// checked). For other options use create(), which says what is wrong.
  explicit Supervisor(const SupervisorOptions& o = {}) : o_(o) {
    FSD_ASSERT(o.valid(nullptr), "invalid SupervisorOptions (use Supervisor::create to get the reason)");
  }

  /// Raises a fault; true when it is the cause (no fault before it).
  bool raise(StackFault f, const char* why) noexcept {
    if (fault_ != StackFault::none) return false;
    fault_ = f;
    reason_ = why;
    return true;
  }
  StackFault fault() const noexcept { return fault_; }
  const char* fault_reason() const noexcept { return reason_; }

  /// Restarts the no-progress clock at position p (the EKF's) and time t.
  void restart_progress(const Eigen::Vector2d& p, double t) noexcept {
    progress_at_ = p;
    progress_t_ = t;
  }
  /// The no-progress watch, every step: while `driving` the clock restarts whenever the car
  /// has covered stall_distance_m; true once it has not for longer than stall_timeout_s.
  bool stalled(bool driving, const Eigen::Vector2d& p, double t) noexcept {
    if (!driving || (p - progress_at_).norm() >= o_.stall_distance_m) {
      restart_progress(p, t);
      return false;
    }
    return t - progress_t_ > o_.stall_timeout_s;
  }
  /// When the car last made progress (the no-progress clock's start) [s].
  double progress_time_s() const noexcept { return progress_t_; }
  const SupervisorOptions& options() const noexcept { return o_; }

 private:
  SupervisorOptions o_;
  StackFault fault_ = StackFault::none;
  const char* reason_ = "";
  Eigen::Vector2d progress_at_ = Eigen::Vector2d::Zero();
  double progress_t_ = 0.0;
};

}  // namespace fsd::mission
