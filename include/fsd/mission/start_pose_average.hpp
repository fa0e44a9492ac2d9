// SPDX-License-Identifier: MIT
#pragma once
// StartPoseAverage: the path missions (acceleration, skidpad, EBS test) place their
// hard-coded path in the frame of the start pose, so one noisy heading sample would turn
// the whole path: the pose is the mean of the GNSS poses received while the car stands on
// the start line (positions averaged, headings averaged as unit vectors).
#include <cmath>

#include "fsd/core/pose2.hpp"
#include "fsd/mission/gnss_pose.hpp"

namespace fsd::mission {

class StartPoseAverage {
 public:
  /// Feeds a sample; finite GNSS poses are added to the mean.
  void add(const estimation::SensorSample& s) noexcept {
    const auto p = pairer_.add(s, /*finite_only=*/true);
    if (!p) return;
    x_ += p->x_m;
    y_ += p->y_m;
    sin_ += std::sin(p->yaw_rad);
    cos_ += std::cos(p->yaw_rad);
    if (n_++ == 0) first_t_ = p->t_s;
    last_t_ = p->t_s;
  }
  int count() const noexcept { return n_; }
  /// Time between the first and the last pose of the mean [s].
  double span_s() const noexcept { return n_ > 0 ? last_t_ - first_t_ : 0.0; }
  /// The mean pose; requires count() > 0.
  Pose2d mean() const noexcept { return Pose2d{x_ / n_, y_ / n_, std::atan2(sin_, cos_)}; }

 private:
  GnssPosePairer pairer_;
  double x_ = 0.0, y_ = 0.0, sin_ = 0.0, cos_ = 0.0, first_t_ = 0.0, last_t_ = 0.0;
  int n_ = 0;
};

}  // namespace fsd::mission
