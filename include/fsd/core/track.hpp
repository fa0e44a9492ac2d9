// SPDX-License-Identifier: MIT
#pragma once
// A track layout: cones per class, start pose, closed/open, timekeeping lines and
// an optional ground-truth centerline. Plain data plus geometric summaries.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/kd_tree.hpp"
#include "fsd/core/pose2.hpp"

namespace fsd {

struct TimekeepingLine {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
};

struct CenterlinePoint {
  double x = 0, y = 0;
  double width_left_m = 0, width_right_m = 0;
};

struct BoundingBox {
  Eigen::Vector2d min = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d max = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  bool empty() const { return !(min.x() <= max.x()); }
  void extend(const Eigen::Vector2d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
};

/// Polyline length through points in order; closes the loop when `closed`.
inline double polyline_length(const std::vector<Eigen::Vector2d>& pts, bool closed) {
  double len = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) len += (pts[i] - pts[i - 1]).norm();
  if (closed && pts.size() > 2) len += (pts.front() - pts.back()).norm();
  return len;
}

struct Track {
  std::string name;
  /// Cones indexed by ConeColor. Order within a class is the file's order,
  /// usually the boundary order along the lap; fsd/core/boundary_order.hpp puts
  /// lists that are not in driving order into it.
  std::array<std::vector<Coned>, kConeColorCount> cones{};
  /// Virtual boundary points (PacSim "invisible"): shape the lane, are not cones.
  std::vector<Eigen::Vector2d> virtual_boundary;
  Pose2d start{};
  bool closed = false;
  std::vector<TimekeepingLine> timekeeping;
  std::optional<std::vector<CenterlinePoint>> centerline;

  std::vector<Coned>& of(ConeColor c) { return cones[static_cast<std::size_t>(c)]; }
  const std::vector<Coned>& of(ConeColor c) const { return cones[static_cast<std::size_t>(c)]; }
  std::size_t count(ConeColor c) const { return of(c).size(); }
  std::size_t cone_count() const {
    std::size_t n = 0;
    for (const auto& v : cones) n += v.size();
    return n;
  }
  void add(Coned cone) { of(cone.color).push_back(std::move(cone)); }

  std::vector<Eigen::Vector2d> positions(ConeColor c) const {
    std::vector<Eigen::Vector2d> out;
    out.reserve(count(c));
    for (const auto& cone : of(c)) out.push_back(cone.position);
    return out;
  }
  /// Left boundary = blue cones, right = yellow (FS rules, driving direction).
  double left_length_m() const { return polyline_length(positions(ConeColor::blue), closed); }
  double right_length_m() const { return polyline_length(positions(ConeColor::yellow), closed); }

  /// Lane width range: for every blue cone the distance to the nearest yellow
  /// cone and vice versa; {min, max} over all of them. {0, 0} without both
  /// sides. O(n log n) (k-d tree).
  std::pair<double, double> lane_width_range_m() const {
    const auto blue = positions(ConeColor::blue);
    const auto yellow = positions(ConeColor::yellow);
    if (blue.empty() || yellow.empty()) return {0.0, 0.0};
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    auto scan = [&](const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to) {
      const KdTree2d tree(to);
      for (const auto& a : from) {
        double d2 = 0.0;
        tree.nearest(a, &d2);
        lo = std::min(lo, std::sqrt(d2));
        hi = std::max(hi, std::sqrt(d2));
      }
    };
    scan(blue, yellow);
    scan(yellow, blue);
    return {lo, hi};
  }

  BoundingBox bounding_box() const {
    BoundingBox box;
    for (const auto& v : cones)
      for (const auto& c : v) box.extend(c.position);
    for (const auto& p : virtual_boundary) box.extend(p);
    for (const auto& l : timekeeping) {
      box.extend(l.a);
      box.extend(l.b);
    }
    return box;
  }
};

}  // namespace fsd
