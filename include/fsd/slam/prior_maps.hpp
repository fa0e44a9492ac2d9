// SPDX-License-Identifier: MIT
#pragma once
// Prior track shapes for the disciplines the handbook defines (paper: "hard-
// coded in FastSLAM with a particular cone variance"). Instead of a list of
// cones (whose exact placement along a circle or a straight the handbook does
// not fix) the prior is the set of lines and circles the cones stand on; an
// observed cone is weighted by a Gaussian of its distance to the nearest one.
//  - Acceleration: two lines y = +-w/2 in the start frame (x along the lane,
//    start line at x = 0); w is unknown: every particle carries its own width.
//  - Skidpad: circle centres (0, +-d/2), radii inner/2 and outer/2, and the
//    entry/exit lane lines y = +-lane/2 (crossing point at the origin, driving +x).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace fsd::slam {

struct SkidpadGeometry {
  double centre_distance_m = 18.25;  ///< handbook
  double inner_diameter_m = 15.25;   ///< handbook, cone centres
  double outer_diameter_m = 21.25;   ///< handbook, cone centres
  double lane_width_m = 3.0;         ///< entry/exit lane (handbook)
  double lane_half_length_m = 25.0;  ///< entry/exit lane lines span |x| <= this
};

/// Distance of p to the nearest acceleration lane line (x >= -5 m, length ignored).
inline double acceleration_line_distance(const Eigen::Vector2d& p, double lane_width_m) noexcept {
  return std::abs(std::abs(p.y()) - 0.5 * lane_width_m);
}

/// Distance of p to the nearest skidpad circle or lane line.
inline double skidpad_distance(const Eigen::Vector2d& p, const SkidpadGeometry& g = {}) noexcept {
  double best = std::numeric_limits<double>::infinity();
  for (double cy : {-0.5 * g.centre_distance_m, 0.5 * g.centre_distance_m}) {
    const double r = std::hypot(p.x(), p.y() - cy);
    best = std::min({best, std::abs(r - 0.5 * g.inner_diameter_m), std::abs(r - 0.5 * g.outer_diameter_m)});
  }
  // The lane lines run outside the circles only (|x| beyond the outer ring).
  if (std::abs(p.x()) <= g.lane_half_length_m && std::abs(p.x()) >= 0.5 * g.outer_diameter_m - 1.0)
    best = std::min(best, std::abs(std::abs(p.y()) - 0.5 * g.lane_width_m));
  return best;
}

}  // namespace fsd::slam
