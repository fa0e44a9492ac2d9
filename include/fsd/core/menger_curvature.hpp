// SPDX-License-Identifier: MIT
#pragma once
// Curvature of the circle through three points (Menger curvature: 4 x the triangle's area
// over the product of its sides). The stack's corner speed limits, the swept path and the
// simulator's track geometry use it on polylines whose points are centimetres to metres
// apart.
#include <Eigen/Core>

namespace fsd {

/// Signed curvature [1/m] of the circle through a, b, c: positive when a -> b -> c turns
/// left. 0 when they are collinear, or when two of them (nearly) coincide: the product of
/// the three distances at most 1e-9 m^3 (points about a millimetre apart).
inline double menger_curvature(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) noexcept {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double den = ab.norm() * (c - b).norm() * ac.norm();
  if (!(den > 1e-9)) return 0.0;
  return 2.0 * (ab.x() * ac.y() - ab.y() * ac.x()) / den;
}

}  // namespace fsd
