// SPDX-License-Identifier: MIT
#pragma once
// The pure-pursuit target on a polyline: the point where the path leaves the circle of
// radius `look` around the car, interpolated on that segment. The mapping lap's path is
// a chain of gate points 2-6 m apart: aiming at the first *vertex* beyond the lookahead
// would make the effective lookahead jump with the gate spacing and turn the car in late
// (docs/decisions/control.md).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <span>

namespace fsd::control {

/// The first point at distance `look` from `from` along the polyline: on the first
/// segment whose end is at least `look` away. A path that starts outside the circle gives
/// its first vertex beyond the start; a path entirely inside it gives its last point.
/// Needs a non-empty path.
inline Eigen::Vector2d lookahead_point(std::span<const Eigen::Vector2d> path, const Eigen::Vector2d& from,
                                       double look) noexcept {
  for (std::size_t i = 1; i < path.size(); ++i) {
    if ((path[i] - from).norm() < look) continue;
    const Eigen::Vector2d a = path[i - 1] - from, seg = path[i] - path[i - 1];
    if (a.norm() >= look) return path[i];  // both ends outside: no crossing to interpolate
    // |a + u seg| = look: the larger root is where the segment leaves the circle.
    const double qa = seg.squaredNorm(), qb = 2.0 * a.dot(seg), qc = a.squaredNorm() - look * look;
    const double u = (-qb + std::sqrt(std::max(0.0, qb * qb - 4.0 * qa * qc))) / (2.0 * qa);
    return path[i - 1] + std::clamp(u, 0.0, 1.0) * seg;
  }
  return path.back();
}

}  // namespace fsd::control
