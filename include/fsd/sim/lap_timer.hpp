// SPDX-License-Identifier: MIT
#pragma once
// Timekeeping: crossings of a timekeeping line (a segment between two
// photocells), in the driving direction, interpolated to the crossing instant.
#include <Eigen/Core>
#include <limits>
#include <optional>

#include "fsd/core/track.hpp"

namespace fsd::sim {

class LineCrossingDetector {
 public:
  /// `forward` is the driving direction through the line; crossings against it
  /// are ignored. Crossings closer than `min_interval_s` to the previous one are
  /// ignored too (photocell debounce).
  LineCrossingDetector(const TimekeepingLine& line, const Eigen::Vector2d& forward,
                       double min_interval_s = 1.0) noexcept
      : a_(line.a), b_(line.b), forward_(forward), min_interval_s_(min_interval_s) {}

  /// Checks the motion p0 (at t0) -> p1 (at t1); returns the crossing time.
  std::optional<double> update(const Eigen::Vector2d& p0, double t0, const Eigen::Vector2d& p1,
                               double t1) noexcept {
    const Eigen::Vector2d d = p1 - p0;
    if (d.dot(forward_) <= 0.0) return std::nullopt;
    const Eigen::Vector2d e = b_ - a_;
    const double denom = cross(d, e);
    if (denom == 0.0) return std::nullopt;
    // p0 + u d = a + w e, u in [0, 1), w in [0, 1]
    const double u = cross(a_ - p0, e) / denom;
    const double w = cross(a_ - p0, d) / denom;
    if (u < 0.0 || u >= 1.0 || w < 0.0 || w > 1.0) return std::nullopt;
    const double t = t0 + u * (t1 - t0);
    if (t - last_s_ < min_interval_s_) return std::nullopt;
    last_s_ = t;
    return t;
  }

 private:
  static double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) noexcept {
    return a.x() * b.y() - a.y() * b.x();
  }
  Eigen::Vector2d a_, b_, forward_;
  double min_interval_s_;
  // -inf: no crossing yet (a plain double: GCC 12 -O3 misreports an optional<double>
  // member as maybe-uninitialised).
  double last_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace fsd::sim
