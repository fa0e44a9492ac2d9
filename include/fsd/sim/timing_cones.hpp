// SPDX-License-Identifier: MIT
#pragma once
// Big orange cones at the timekeeping lines. On a real track the start/finish line is
// marked by big orange cones, two on each side of the lane just before and after it (the
// rules' layouts); a layout file may give only the timing points (photocells). The
// simulator then places those cones, so that the stack can see where the line is, as it
// would at the venue.
#include <Eigen/Core>
#include <cmath>

#include "fsd/core/track.hpp"
#include "fsd/sim/reference_path.hpp"

namespace fsd::sim {

struct TimingConeOptions {
  double along_offset_m = 0.65;  ///< the cones stand this far before and after the line [m]
  double marked_radius_m = 2.0;  ///< a big orange cone this close to where the line meets a boundary marks it [m]
  double outside_m = 0.5;        ///< the cones stand this far outside the lane's edge, beside the boundary row [m]
  double clearance_m = 0.5;      ///< no cone is placed this close to a cone of the file: two cones cannot share a base [m]
};

inline bool stands_on_a_cone(const Track& track, const Eigen::Vector2d& at, double clearance_m) {
  for (const auto& list : track.cones)
    for (const Coned& c : list)
      if ((c.position - at).norm() < clearance_m) return true;
  return false;
}

/// Adds the four big orange cones of every timekeeping line of `track` that is not marked
/// yet, just outside the lane's edges of `path` (the track's true centerline) where the
/// line crosses it: beside the boundary rows, not in them, so the lane stays as wide. A cone that would stand on a cone of the file (closer than `clearance_m`) is left
/// out: that cone already marks the spot. Returns the number of cones added.
inline int mark_timing_lines(Track& track, const ReferencePath& path, const TimingConeOptions& o = {}) {
  int added = 0;
  for (const TimekeepingLine& line : track.timekeeping) {
    const double s = path.project(0.5 * (line.a + line.b)).s_m;
    const Eigen::Vector2d c = path.point_at(s);
    const double h = path.heading_at(s);
    const Eigen::Vector2d fwd(std::cos(h), std::sin(h)), left(-fwd.y(), fwd.x());
    const Eigen::Vector2d edges[2] = {c + (path.width_left_at(s) + o.outside_m) * left,
                                      c - (path.width_right_at(s) + o.outside_m) * left};
    bool marked = false;
    for (const Coned& b : track.of(ConeColor::orange_big))
      for (const Eigen::Vector2d& e : edges) marked = marked || (b.position - e).norm() < o.marked_radius_m;
    if (marked) continue;
    for (const Eigen::Vector2d& e : edges)
      for (double along : {-o.along_offset_m, o.along_offset_m}) {
        const Eigen::Vector2d at = e + along * fwd;
        if (stands_on_a_cone(track, at, o.clearance_m)) continue;
        Coned cone;
        cone.position = at;
        cone.color = ConeColor::orange_big;
        track.add(cone);
        ++added;
      }
  }
  return added;
}

}  // namespace fsd::sim
