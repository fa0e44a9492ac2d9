// SPDX-License-Identifier: MIT
#pragma once
// MappingLapTracker: the controller of the mapping lap, where the path ahead is only as
// long as the mapped cones reach. Pure pursuit from the rear axle on control::swept_path
// of the local path (the car's swept band, not its rear axle, centred on the gate
// midpoints), with a lookahead that grows with speed. The speed target is the lowest of:
//  - each corner's curvature limit (a lateral acceleration) plus what braking before the
//    corner takes off; the distance the P speed loop needs to react is not counted;
//  - a stop within the path's length (the path ends where the mapped cones end);
//  - the caller's limit (degraded sensors) and the lap's maximum speed.
// A P loop on the speed turns the target into a drive/brake force.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fsd/control/lookahead_point.hpp"
#include "fsd/control/pure_pursuit.hpp"
#include "fsd/control/swept_path.hpp"
#include "fsd/core/angle.hpp"
#include "fsd/core/menger_curvature.hpp"
#include "fsd/core/option_check.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/models/resistance.hpp"
#include "fsd/models/vehicle_params.hpp"

namespace fsd::control {

struct MappingLapOptions {
  double max_speed_mps = 16.0;        ///< the lap's speed limit [m/s]
  double lateral_accel_mps2 = 11.0;   ///< curvature speed limit on the local path [m/s^2]
  double path_decel_mps2 = 12.0;      ///< the car can stop within the local path at this [m/s^2]
  double curve_decel_mps2 = 2.0;      ///< braking credited before each corner (0: the tightest corner limits at once) [m/s^2]
  double curve_lag_s = 0.5;           ///< the distance covered in this time is taken off each corner's braking distance [s]
  double swept_path_fraction = 0.7;   ///< rear axle on the swept path moved inward by this fraction of its inset (0: gate midpoints)
  double lookahead_time_s = 0.3;      ///< pure-pursuit lookahead = speed x this, clamped to the two below [s]
  double lookahead_min_m = 2.5;       ///< [m]
  double lookahead_max_m = 8.0;       ///< [m]
  double speed_gain_per_s = 2.0;      ///< P speed loop: force = mass x gain x (target - speed) + resistance [1/s]
  double creep_speed_mps = 2.0;       ///< floor of the stop-within-path limit, and the speed without a path [m/s]
  double stop_margin_m = 1.0;         ///< the stop-within-path limit stops this far before the path's end [m]

  bool valid(std::string* why) const {
    return OptionCheck(why, "mapping.")
        .positive("max_speed_mps", max_speed_mps)
        .positive("lateral_accel_mps2", lateral_accel_mps2)
        .positive("path_decel_mps2", path_decel_mps2)
        .non_negative("curve_decel_mps2", curve_decel_mps2)
        .non_negative("curve_lag_s", curve_lag_s)
        .in_range("swept_path_fraction", swept_path_fraction, 0.0, 1.0)
        .non_negative("lookahead_time_s", lookahead_time_s)
        .positive("lookahead_min_m", lookahead_min_m)
        .at_least("lookahead_max_m", lookahead_max_m, lookahead_min_m)
        .positive("speed_gain_per_s", speed_gain_per_s)
        .positive("creep_speed_mps", creep_speed_mps)
        .non_negative("stop_margin_m", stop_margin_m)
        .ok();
  }
};

class MappingLapTracker {
 public:
  struct Command {
    double steer_rad = 0.0;
    double force_N = 0.0;
  };

  /// A tracker for paths of up to max_points points (set_path does not allocate).
  static Expected<MappingLapTracker> create(const VehicleParams& car, const MappingLapOptions& o,
                                            std::size_t max_points) {
    std::string why;
    if (!car.valid(&why) || !o.valid(&why)) return Status(StatusCode::invalid_argument, "MappingLapTracker: " + why);
    return MappingLapTracker(car, o, max_points);
  }

  /// The local path (gate midpoints, from the car on); longer paths are cut to max_points.
  void set_path(std::span<const Eigen::Vector2d> path) noexcept {
    const std::size_t n = std::min(path.size(), path_.capacity());
    path_.assign(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(n));
    steer_path_.resize(n);
    swept_path(path_, steer_path_, car_, o_.swept_path_fraction);
  }
  /// Steering and force for a car at `pose` driving at speed v, under `speed_limit_mps`.
  Command command(const Pose2d& pose, double v_mps, double speed_limit_mps) const noexcept {
    const double v = std::max(0.0, v_mps);
    if (path_.size() < 2) return {0.0, speed_force(std::min(o_.creep_speed_mps, o_.max_speed_mps), v)};
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    const Eigen::Vector2d rear(pose.x - c * car_.lr_m, pose.y - s * car_.lr_m);
    const double look = std::clamp(o_.lookahead_time_s * v, o_.lookahead_min_m, o_.lookahead_max_m);
    const Eigen::Vector2d d = lookahead_point(steer_path_, rear, look) - rear;
    const double alpha = angle_diff(std::atan2(d.y(), d.x()), pose.yaw);
    Command out;
    out.steer_rad = std::clamp(pure_pursuit_steer(car_.wheelbase_m(), alpha, d.norm()), -car_.max_steer_rad,
                               car_.max_steer_rad);
    out.force_N = speed_force(std::min({o_.max_speed_mps, speed_limit_mps, target_speed(v)}), v);
    return out;
  }
  std::span<const Eigen::Vector2d> path() const noexcept { return path_; }

 private:
  MappingLapTracker(const VehicleParams& car, const MappingLapOptions& o, std::size_t max_points) : car_(car), o_(o) {
    path_.reserve(max_points);
    steer_path_.reserve(max_points);
  }
  /// The curvature limits of the corners ahead and the stop within the path, at speed v.
  double target_speed(double v) const noexcept {
    double v_curve = 1e9, path_len = 0.0;
    for (std::size_t i = 1; i < path_.size(); ++i) {
      path_len += (path_[i] - path_[i - 1]).norm();  // to corner i
      if (i + 1 < path_.size()) {
        const double kappa = std::abs(menger_curvature(path_[i - 1], path_[i], path_[i + 1]));
        const double braking_m = std::max(0.0, path_len - o_.curve_lag_s * v);
        if (kappa > 1e-6)
          v_curve = std::min(v_curve, std::sqrt(o_.lateral_accel_mps2 / kappa + 2.0 * o_.curve_decel_mps2 * braking_m));
      }
    }
    const double v_stop = std::sqrt(2.0 * o_.path_decel_mps2 * std::max(0.0, path_len - o_.stop_margin_m));
    return std::min(v_curve, std::max(v_stop, o_.creep_speed_mps));
  }
  double speed_force(double v_target, double v) const noexcept {
    const double f = car_.mass_kg * o_.speed_gain_per_s * (v_target - v) + resistance_force(car_, v);
    return std::clamp(f, -car_.max_brake_force_N, car_.max_drive_force_N);
  }

  VehicleParams car_;
  MappingLapOptions o_;
  std::vector<Eigen::Vector2d> path_, steer_path_;
};

}  // namespace fsd::control
