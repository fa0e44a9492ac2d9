// SPDX-License-Identifier: MIT
#pragma once
// SlamTimeAligner: FastSLAM runs at the capture times of the cone frames, the controller
// at its own rate. Perception is late (a frame arrives after it was captured), so the
// filter is propagated to each frame's capture time with the EKF's velocities (piecewise
// constant between control steps: the first recorded velocity at or after a time is the
// one in effect), weighted by each GNSS pose on the way (paper: w_p), and then updated with
// the frame. The SLAM pose belongs to the last frame's capture time; the EKF's motion
// since then brings it to now.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>

#include "fsd/core/angle.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/estimation/vehicle_ekf.hpp"
#include "fsd/mission/gnss_pose.hpp"
#include "fsd/mission/stack_io.hpp"
#include "fsd/slam/fast_slam.hpp"

namespace fsd::mission {

class SlamTimeAligner {
 public:
  /// Control steps of velocity history kept (2.56 s at 100 Hz: longer than any perception
  /// latency) and GNSS poses waiting for the filter to reach them.
  static constexpr std::size_t kVelocities = 256, kGnssPoses = 32;

  /// The filter starts at time t (FastSLAM reset at the start pose).
  void start(double t) noexcept { t_slam_ = t; }
  /// The EKF's velocities and pose at control time t.
  void record_velocity(double t, const estimation::VehicleEstimate& e) noexcept {
    velocities_[head_ % kVelocities] = {t, e.vx_mps(), e.vy_mps(), e.yaw_rate_radps(), e.pose()};
    ++head_;
  }
  /// GNSS samples since the last step (time order): poses are queued for the filter.
  void add_gnss(const estimation::SensorSample& s) noexcept {
    if (const auto pose = pairer_.add(s); pose && gnss_n_ < kGnssPoses) gnss_[gnss_n_++] = *pose;
  }
  /// Propagates `slam` to the frame's capture time and updates it with the frame. A frame
  /// older than the filter (out of order) or without a finite time is not used: nullopt.
  std::optional<slam::SlamUpdateResult> update(slam::FastSlam& slam, const ConeFrame& f) noexcept {
    if (!std::isfinite(f.t_s) || f.t_s < t_slam_) return std::nullopt;
    advance(slam, f.t_s);
    return slam.update(f.cones);
  }
  /// The SLAM pose (at the last frame's capture time) moved by the EKF's motion since.
  Pose2d current_pose(const slam::FastSlam& slam, const estimation::VehicleEstimate& e) const noexcept {
    const Pose2d at = slam.best_pose();
    const Pose2d then = velocity_at(t_slam_).ekf_pose, now = e.pose();
    const double c0 = std::cos(then.yaw), s0 = std::sin(then.yaw);
    const double dx = now.x - then.x, dy = now.y - then.y;
    const double fx = c0 * dx + s0 * dy, fy = -s0 * dx + c0 * dy;  // in the frame of `then`
    const double c1 = std::cos(at.yaw), s1 = std::sin(at.yaw);
    return Pose2d{at.x + c1 * fx - s1 * fy, at.y + s1 * fx + c1 * fy, wrap_angle(at.yaw + angle_diff(now.yaw, then.yaw))};
  }
  double filter_time_s() const noexcept { return t_slam_; }

 private:
  struct Velocity {
    double t, vx, vy, r;
    Pose2d ekf_pose;
  };
  static constexpr double kEps = 1e-9;  ///< time comparisons [s]

  /// The velocity in effect at time t: the first recorded sample at or after t.
  Velocity velocity_at(double t) const noexcept {
    const std::size_t n = std::min<std::size_t>(head_, kVelocities);
    const Velocity* best = &velocities_[(head_ - 1) % kVelocities];
    for (std::size_t k = 0; k < n; ++k) {
      const Velocity& v = velocities_[(head_ - 1 - k) % kVelocities];
      if (v.t + kEps < t) break;
      best = &v;
    }
    return *best;
  }
  /// Predicts to t_target in pieces: at each velocity change and each GNSS pose, whose
  /// weights are applied at its own time.
  void advance(slam::FastSlam& slam, double t_target) noexcept {
    std::size_t g = 0;
    while (t_slam_ < t_target - kEps) {
      double t_next = t_target;
      while (g < gnss_n_ && gnss_[g].t_s <= t_slam_ + kEps) ++g;  // older than the filter: skipped
      if (g < gnss_n_ && gnss_[g].t_s < t_next) t_next = gnss_[g].t_s;
      const Velocity v = velocity_at(t_slam_ + kEps);
      if (v.t > t_slam_ + kEps && v.t < t_next) t_next = v.t;
      (void)slam.predict(t_next - t_slam_, v.vx, v.vy, v.r);
      t_slam_ = t_next;
      const GnssPose* p = g < gnss_n_ ? &gnss_[g] : nullptr;
      if (p && std::abs(p->t_s - t_slam_) < GnssPosePairer::kSameStampS && p->sigma_xy_m > 0.0 && p->sigma_yaw_rad > 0.0) {
        (void)slam.update_gnss(p->pose(), p->sigma_xy_m, p->sigma_yaw_rad);
        ++g;
      }
    }
    // Keep the GNSS poses not yet reached.
    std::size_t k = 0;
    for (std::size_t i = g; i < gnss_n_; ++i) gnss_[k++] = gnss_[i];
    gnss_n_ = k;
  }

  std::array<Velocity, kVelocities> velocities_{};
  std::size_t head_ = 0;
  std::array<GnssPose, kGnssPoses> gnss_{};
  std::size_t gnss_n_ = 0;
  GnssPosePairer pairer_;
  double t_slam_ = 0.0;
};

}  // namespace fsd::mission
