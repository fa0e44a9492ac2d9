// SPDX-License-Identifier: MIT
#pragma once
// Test-only: could a correct gate path start at all from this view? Used to tell the
// planner's failures from views that hold no gate of the lane (local views and the
// simulated detector's frames).
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "fsd/core/track.hpp"
#include "fsd/planning/centerline.hpp"

namespace fsd::planning::testing {

// Is there a gate of the true lane among the cones in view: a left-boundary cone (blue or
// orange) and a right-boundary cone (yellow or orange) of the track, both in view, as far
// apart as GateTreeOptions allows, with their midpoint within its search radius of the car
// and within 1 m of the true centerline's next 10 m (`ahead`)? Without one, no gate path
// can start in the lane: only the one-boundary fallback (a row of known colour, or the
// colour-blind row) can pass.
inline bool lane_gate_in_view(const Track& t, const Pose2d& pose, const LocalViewOptions& view,
                              const std::vector<Eigen::Vector2d>& ahead) {
  const GateTreeOptions o;
  auto in_view = [&](const Coned& c) { return view.sees(pose.inverse_transform(c.position)); };
  std::vector<Eigen::Vector2d> left, right;
  for (ConeColor c : {ConeColor::blue, ConeColor::orange_big, ConeColor::orange_small})
    for (const Coned& k : t.of(c))
      if (in_view(k)) left.push_back(k.position);
  for (ConeColor c : {ConeColor::yellow, ConeColor::orange_big, ConeColor::orange_small})
    for (const Coned& k : t.of(c))
      if (in_view(k)) right.push_back(k.position);
  const Eigen::Vector2d car(pose.x, pose.y);
  for (const auto& l : left)
    for (const auto& r : right) {
      const double w = (l - r).norm();
      if (w < o.min_gate_width_m || w > o.max_gate_width_m) continue;
      const Eigen::Vector2d m = 0.5 * (l + r);
      if ((m - car).norm() > o.search_radius_m) continue;
      for (const auto& a : ahead)
        if ((m - a).norm() < 1.0) return true;
    }
  return false;
}

/// The true centerline's points within `length_m` ahead of the car, from the point of
/// `dense` (a closed polyline in driving direction, points 2 m apart) nearest to the car
/// among those running within 90 deg of its heading (a hairpin's returning lane may be
/// nearer).
inline std::vector<Eigen::Vector2d> centerline_ahead(const std::vector<Eigen::Vector2d>& dense,
                                                     const Pose2d& car, double length_m) {
  const Eigen::Vector2d p(car.x, car.y), heading(std::cos(car.yaw), std::sin(car.yaw));
  std::size_t nearest = 0;
  double best = 1e300;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    const Eigen::Vector2d d = dense[(i + 1) % dense.size()] - dense[i];
    if (d.dot(heading) <= 0.0 || (dense[i] - p).squaredNorm() >= best) continue;
    best = (dense[i] - p).squaredNorm();
    nearest = i;
  }
  std::vector<Eigen::Vector2d> ahead;
  for (std::size_t k = 0; 2.0 * static_cast<double>(k) <= length_m; ++k)
    ahead.push_back(dense[(nearest + k) % dense.size()]);
  return ahead;
}

}  // namespace fsd::planning::testing
