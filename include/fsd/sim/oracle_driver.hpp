// SPDX-License-Identifier: MIT
#pragma once
// The oracle: pure pursuit on the true centerline, at the QSS speed profile
// scaled down. It sees the truth, so it is the reference the real stack is
// compared with, and the driver that exercises the world until the stack lands.
#include <algorithm>
#include <cmath>
#include <string>

#include "fsd/core/status.hpp"
#include "fsd/models/resistance.hpp"
#include "fsd/sim/actuators.hpp"
#include "fsd/sim/driver.hpp"
#include "fsd/sim/qss_profile.hpp"
#include "fsd/sim/reference_path.hpp"
#include "fsd/sim/truth.hpp"

namespace fsd::sim {

struct OracleOptions {
  double speed_scale = 0.7;        ///< fraction of the QSS speed profile
  double lookahead_min_m = 2.0;
  double lookahead_time_s = 0.25;  ///< lookahead = speed x this, clamped
  double lookahead_max_m = 12.0;
  double speed_gain_per_s = 2.0;   ///< longitudinal P gain on speed error
  double speed_preview_s = 0.3;    ///< read the profile this far ahead
  double stop_decel_mps2 = 6.0;    ///< braking after the run ends

  bool valid(std::string* why = nullptr) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (!(speed_scale > 0.0 && speed_scale <= 1.5)) return fail("speed_scale must be in (0, 1.5]");
    if (!(lookahead_min_m > 0.0 && lookahead_max_m >= lookahead_min_m))
      return fail("need 0 < lookahead_min_m <= lookahead_max_m");
    if (!(lookahead_time_s >= 0.0 && speed_gain_per_s > 0.0 && speed_preview_s >= 0.0))
      return fail("lookahead_time_s, speed_preview_s must be >= 0 and speed_gain_per_s > 0");
    if (!(stop_decel_mps2 > 0.0)) return fail("stop_decel_mps2 must be > 0");
    return true;
  }
};

class OracleDriver {
 public:
  /// `path` and `profile` (its QSS profile, one speed per path sample) must outlive the
  /// driver. Invalid options or parameters are an error naming the field.
  static Expected<OracleDriver> create(const ReferencePath& path, const QssProfile& profile,
                                       const VehicleParams& params, const OracleOptions& options = {}) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "OracleOptions: " + why);
    if (!params.valid(&why)) return Status(StatusCode::invalid_argument, "VehicleParams: " + why);
    if (path.size() == 0 || profile.speed_mps.size() != path.size())
      return Status(StatusCode::invalid_argument, "OracleDriver: the speed profile needs one speed per path sample");
    return OracleDriver(path, profile, params, options);
  }

  VehicleCommand step(const DriverInput& in) noexcept {
    const TruthSample& truth = in.truth;
    const Eigen::Vector2d heading(std::cos(truth.pose.yaw), std::sin(truth.pose.yaw));
    const Eigen::Vector2d rear = truth.pose.translation() - p_.lr_m * heading;
    const PathProjection proj = path_.project(truth.pose.translation(), have_s_ ? s_ : -1.0);
    s_ = proj.s_m;
    have_s_ = true;
    const double v = std::max(0.0, truth.velocity_mps.x());

    // Pure pursuit from the rear axle: steer onto the circle through the
    // lookahead point. A short minimum lookahead keeps the car inside 3 m wide
    // hairpins (tested on every closed layout in data/tracks).
    const double ld = std::clamp(v * o_.lookahead_time_s, o_.lookahead_min_m, o_.lookahead_max_m);
    const Eigen::Vector2d target = path_.point_at(s_ + ld);
    const Eigen::Vector2d d = target - rear;
    const double alpha = angle_diff(std::atan2(d.y(), d.x()), truth.pose.yaw);
    VehicleCommand cmd;
    cmd.steer_rad = std::atan2(2.0 * p_.wheelbase_m() * std::sin(alpha), std::max(d.norm(), 1e-3));

    const double v_target = stopping_ ? 0.0 : target_speed(s_ + v * o_.speed_preview_s);
    double accel = o_.speed_gain_per_s * (v_target - v);
    if (stopping_) {
      // Ramp the braking in (jerk ~ 20 m/s^3) instead of a step.
      stop_decel_ = std::min(o_.stop_decel_mps2, stop_decel_ + 0.2);
      accel = std::max(accel, -stop_decel_);
    }
    if (stopping_ && v < 0.05) accel = -o_.stop_decel_mps2;  // hold at rest
    cmd.force_N = p_.mass_kg * accel + resistance_force(p_, v);
    return cmd;
  }

  double target_speed(double s) const noexcept {
    const double u = path_.normalise(s) / path_.spacing_m();
    const std::size_t i = std::min(profile_.speed_mps.size() - 1, static_cast<std::size_t>(u));
    return o_.speed_scale * profile_.speed_mps[i];
  }
  /// After the run: brake to a standstill and hold.
  void request_stop() noexcept { stopping_ = true; }
  double progress_s() const noexcept { return s_; }

 private:
  OracleDriver(const ReferencePath& path, const QssProfile& profile, const VehicleParams& params,
               const OracleOptions& options)
      : path_(path), profile_(profile), p_(params), o_(options) {}

  const ReferencePath& path_;
  const QssProfile& profile_;
  VehicleParams p_;
  OracleOptions o_;
  double s_ = 0.0;
  bool have_s_ = false;
  bool stopping_ = false;
  double stop_decel_ = 0.0;
};

}  // namespace fsd::sim
