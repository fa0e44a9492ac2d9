// SPDX-License-Identifier: MIT
#pragma once
// The sensor region of one particle pose: the annular sector the cone detector sees, in
// which a mapped cone that was not observed counts as missed (negative evidence).
#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "fsd/core/pose2.hpp"
#include "fsd/slam/fast_slam_options.hpp"

namespace fsd::slam {

/// The sensor region (annular sector sensor_min/max_range_m x sensor_fov_rad)
/// of one particle pose: the trigonometry is done once per particle, the
/// test per cone is a rotation and two comparisons (|bearing| <= fov/2 as
/// cos(bearing) >= cos(fov/2), no atan2), and lo/hi bound the sector so the
/// map queries visit only the cells it can touch.
struct SensorRegion {
  double x, y, c, s, min2, max2, cos_half;
  bool all_bearings;
  Eigen::Vector2d lo, hi;

  bool contains(const Eigen::Vector2d& w) const noexcept {
    const double dx = w.x() - x, dy = w.y() - y;
    const double vx = c * dx + s * dy, vy = -s * dx + c * dy;
    const double d2 = vx * vx + vy * vy;
    if (!(d2 >= min2 && d2 <= max2)) return false;
    return all_bearings || vx >= std::sqrt(d2) * cos_half;
  }
};
/// The sensor region of a particle at pose `p` with the sensor of options `o`.
inline SensorRegion sensor_region(const Pose2d& p, const FastSlamOptions& o) noexcept {
  SensorRegion r;
  const double rmin = o.sensor_min_range_m, rmax = o.sensor_max_range_m, h = 0.5 * o.sensor_fov_rad;
  r.x = p.x;
  r.y = p.y;
  r.c = std::cos(p.yaw);
  r.s = std::sin(p.yaw);
  r.min2 = rmin * rmin;
  r.max2 = rmax * rmax;
  r.cos_half = std::cos(h);
  r.all_bearings = h >= std::numbers::pi;
  const Eigen::Vector2d car(p.x, p.y);
  if (r.all_bearings || !std::isfinite(p.yaw)) {
    r.lo = car - Eigen::Vector2d::Constant(rmax);
    r.hi = car + Eigen::Vector2d::Constant(rmax);
    return r;
  }
  // A linear function on the sector peaks at a corner or on the outer arc
  // where the arc crosses an axis direction (bearing of the axis <= h).
  const double ch = r.cos_half, sh = std::sin(h);
  const Eigen::Vector2d right(r.c * ch + r.s * sh, r.s * ch - r.c * sh);  // yaw - h
  const Eigen::Vector2d left(r.c * ch - r.s * sh, r.s * ch + r.c * sh);   // yaw + h
  r.lo = r.hi = car + rmin * right;
  auto add = [&](const Eigen::Vector2d& q) {
    r.lo = r.lo.cwiseMin(q);
    r.hi = r.hi.cwiseMax(q);
  };
  add(car + rmax * right);
  add(car + rmin * left);
  add(car + rmax * left);
  if (r.c >= ch) add(car + Eigen::Vector2d(rmax, 0.0));
  if (-r.c >= ch) add(car - Eigen::Vector2d(rmax, 0.0));
  if (r.s >= ch) add(car + Eigen::Vector2d(0.0, rmax));
  if (-r.s >= ch) add(car - Eigen::Vector2d(0.0, rmax));
  // Margin for the rounding of contains() at the border.
  const Eigen::Vector2d eps = Eigen::Vector2d::Constant(1e-6 * (1.0 + rmax));
  r.lo -= eps;
  r.hi += eps;
  return r;
}

}  // namespace fsd::slam
