// SPDX-License-Identifier: MIT
#pragma once
// A start pose for a track file that gives none (EUFS without `car_start`, an
// EPFL cones file without its centerline, fssim without a starting pose).
//
// Rule: the car is staged behind the start line, facing along the lane (blue
// cones on its left). The start line is marked by big orange cones: they are
// grouped (cones within `line_cluster_m` of each other are one line) and the
// line first along the lane is taken (an acceleration layout also marks its
// finish line). The pose is `behind_line_m` behind the line's centre. Without
// big orange cones the car starts at the gate of the first blue cone listed
// (its midpoint with the nearest yellow cone). "Along the lane" at a point is
// the mean direction of both boundaries (in driving order) at their cones
// nearest the point, blue on the left.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "fsd/core/boundary_order.hpp"
#include "fsd/core/cone.hpp"
#include "fsd/core/kd_tree.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/track.hpp"

namespace fsd {

struct StartPoseOptions {
  double behind_line_m = 0.3;    ///< staging distance behind the start line (rules: acceleration 0.3 m)
  double line_cluster_m = 8.0;   ///< big orange cones this close belong to one line (lanes are 3-5 m)

  bool valid(std::string* why) const {
    if (!(std::isfinite(behind_line_m) && behind_line_m >= 0.0)) {
      if (why) *why = "behind_line_m must be finite and >= 0";
      return false;
    }
    if (!(std::isfinite(line_cluster_m) && line_cluster_m > 0.0)) {
      if (why) *why = "line_cluster_m must be finite and > 0";
      return false;
    }
    return true;
  }
};

struct DerivedStartPose {
  Pose2d pose;
  std::string how;  ///< e.g. "0.30 m behind the big orange start line at (19.86, -14.03), facing along the lane"
};

namespace detail {

/// Both boundaries in driving order (fsd/core/boundary_order.hpp), for the
/// direction of the lane at a point.
class LaneFrame {
 public:
  LaneFrame(const Track& t, const BoundaryLists& lists)
      : left_(picked(t.of(ConeColor::blue), lists.left)),
        right_(picked(t.of(ConeColor::yellow), lists.right)),
        left_tree_(left_),
        right_tree_(right_),
        closed_(t.closed || lists.lane_closed) {}

  /// Unit vector along the lane at p, blue on the left: the mean of both
  /// boundaries' directions at their cones nearest p (the perpendicular of the
  /// gap between those cones when the boundaries are single cones).
  std::optional<Eigen::Vector2d> direction(const Eigen::Vector2d& p) const {
    const std::size_t i = left_tree_.nearest(p), j = right_tree_.nearest(p);
    const Eigen::Vector2d across = left_[i] - right_[j];
    Eigen::Vector2d t = tangent(left_, i) + tangent(right_, j);
    if (!(t.norm() > 1e-9)) t = {across.y(), -across.x()};
    if (t.x() * across.y() - t.y() * across.x() < 0.0) t = -t;
    if (!(t.norm() > 0.0)) return std::nullopt;
    return Eigen::Vector2d(t.normalized());
  }
  /// The yellow cone nearest p.
  Eigen::Vector2d nearest_right(const Eigen::Vector2d& p) const { return right_[right_tree_.nearest(p)]; }

 private:
  static std::vector<Eigen::Vector2d> picked(const std::vector<Coned>& cones, const std::vector<std::size_t>& idx) {
    std::vector<Eigen::Vector2d> out;
    out.reserve(idx.size());
    for (std::size_t k : idx) out.push_back(cones[k].position);
    return out;
  }
  /// Direction of the boundary at its cone k, from its neighbours in driving order.
  Eigen::Vector2d tangent(const std::vector<Eigen::Vector2d>& b, std::size_t k) const {
    const std::size_t n = b.size();
    if (n < 2) return Eigen::Vector2d::Zero();
    const std::size_t prev = closed_ ? (k + n - 1) % n : (k > 0 ? k - 1 : 0);
    const std::size_t next = closed_ ? (k + 1) % n : std::min(k + 1, n - 1);
    const Eigen::Vector2d v = b[next] - b[prev];
    return v.norm() > 0.0 ? Eigen::Vector2d(v.normalized()) : Eigen::Vector2d::Zero();
  }

  std::vector<Eigen::Vector2d> left_, right_;
  KdTree2d left_tree_, right_tree_;
  bool closed_ = false;
};

/// Groups points within `radius` of each other (single linkage); returns the group of each.
inline std::vector<std::size_t> cluster_points(const std::vector<Eigen::Vector2d>& pts, double radius) {
  std::vector<std::size_t> parent(pts.size());
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto root = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const KdTree2d tree(pts);
  for (std::size_t i = 0; i < pts.size(); ++i)
    tree.for_each_within(pts[i], radius, [&](std::size_t j, double) { parent[root(j)] = root(i); });
  for (std::size_t i = 0; i < pts.size(); ++i) parent[i] = root(i);
  return parent;
}

inline std::string describe_pose(const char* what, const Pose2d& p) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s: x %.2f m, y %.2f m, yaw %.3f rad, facing along the lane", what, p.x, p.y, p.yaw);
  return buf;
}

}  // namespace detail

/// The start pose by the rule above; nullopt when the track lacks a blue or a
/// yellow cone. `lists`: the track's boundary_lists() when the caller has them.
inline std::optional<DerivedStartPose> derive_start_pose(const Track& track, const StartPoseOptions& o = {},
                                                         const BoundaryLists* lists = nullptr) {
  const auto& blue_cones = track.of(ConeColor::blue);
  if (blue_cones.empty() || track.of(ConeColor::yellow).empty()) return std::nullopt;
  const detail::LaneFrame lane(track, lists ? *lists : boundary_lists(track));
  auto pose_at = [&](const Eigen::Vector2d& c, double behind) -> std::optional<Pose2d> {
    const auto d = lane.direction(c);
    if (!d) return std::nullopt;
    const Eigen::Vector2d p = c - behind * *d;
    return Pose2d{p.x(), p.y(), std::atan2(d->y(), d->x())};
  };
  const auto big = track.positions(ConeColor::orange_big);
  if (!big.empty()) {
    const auto group = detail::cluster_points(big, o.line_cluster_m);
    std::vector<Eigen::Vector2d> centre(big.size(), Eigen::Vector2d::Zero());
    std::vector<double> count(big.size(), 0.0);
    for (std::size_t i = 0; i < big.size(); ++i) {
      centre[group[i]] += big[i];
      count[group[i]] += 1.0;
    }
    std::vector<Eigen::Vector2d> lines;
    for (std::size_t g = 0; g < big.size(); ++g)
      if (count[g] > 0.0) lines.push_back(centre[g] / count[g]);
    // The start line: the one with the most other lines ahead of it along the lane.
    std::size_t best = 0, best_ahead = 0;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const auto d = lane.direction(lines[k]);
      std::size_t ahead = 0;
      for (const auto& other : lines) ahead += d && (other - lines[k]).dot(*d) > 0.0;
      if (ahead > best_ahead) {
        best = k;
        best_ahead = ahead;
      }
    }
    if (const auto p = pose_at(lines[best], o.behind_line_m)) {
      char what[120];
      std::snprintf(what, sizeof what, "%.2f m behind the start line through the big orange cones at (%.2f, %.2f)",
                    o.behind_line_m, lines[best].x(), lines[best].y());
      return DerivedStartPose{*p, detail::describe_pose(what, *p)};
    }
  }
  const Eigen::Vector2d b0 = blue_cones.front().position;
  const auto p = pose_at(0.5 * (b0 + lane.nearest_right(b0)), 0.0);
  if (!p) return std::nullopt;
  return DerivedStartPose{*p, detail::describe_pose("at the gate of the first blue cone listed", *p)};
}

}  // namespace fsd
