// SPDX-License-Identifier: MIT
#pragma once
// Boundary lists in driving order, whatever order a file lists them in.
//
// Chaining the nearest cones of one boundary fails where two parts of the track
// run close: across the infield of a hairpin the other leg's cones of the same
// colour can be nearer (3 m) than the next cone along the lane (5 m). Gates do
// not have that problem. In a closed loop that does not cross itself the strip
// between two neighbouring parts of the track is infield or outfield, so the
// cones facing each other across it have the same colour; a cone's nearest cone
// of the *other* colour is therefore across its own lane. So:
//  1. gates: every cone with its nearest opposite cone (if closer than
//     max_lane_width_m); their midpoints lie on the lane centre, and parts of
//     the track are a lane width plus the clearance apart there;
//  2. a walk over the gate midpoints from the one nearest the start pose,
//     heading so that blue is on the left, always to the cheapest midpoint
//     ahead: cost = distance * (2 - cos(turn)), so a step at right angles
//     (across to another part of the track) costs twice its length; midpoints
//     passed within a quarter lane width are taken as visited; the walk closes
//     when its start is the cheapest step, otherwise it is also walked
//     backwards from the start (open tracks), and gates it never reached are
//     walked as further pieces;
//  3. each cone is projected onto the walk next to its own gate's midpoint, and
//     the cones are sorted by that arc length.
// A boundary without any opposite cone is walked over its own cones from the
// start pose along its heading. Everything is O(n log n) (k-d trees).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "fsd/core/duplicate_cones.hpp"
#include "fsd/core/geometry_checks.hpp"
#include "fsd/core/kd_tree.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/track.hpp"

namespace fsd {

struct BoundaryOrderOptions {
  /// A blue and a yellow cone further apart than this are not across one lane
  /// (lanes are 3-5 m; 1.5x the widest allows for staggered cones).
  double max_lane_width_m = 7.5;
  /// The walk along the lane steps at most this far (a few missing gates).
  double max_step_m = 30.0;

  bool valid(std::string* why) const {
    if (!(std::isfinite(max_lane_width_m) && max_lane_width_m > 0.0)) {
      if (why) *why = "max_lane_width_m must be finite and > 0";
      return false;
    }
    if (!(std::isfinite(max_step_m) && max_step_m > 0.0)) {
      if (why) *why = "max_step_m must be finite and > 0";
      return false;
    }
    return true;
  }
};

/// Indices of the left (blue) and right (yellow) points in driving order.
struct BoundaryOrder {
  std::vector<std::size_t> left;
  std::vector<std::size_t> right;
  bool closed = false;  ///< the walk along the lane came back to where it started
};

namespace detail {

/// A polyline the cones are sorted along (the walk over gate midpoints).
struct Guide {
  std::vector<std::size_t> position;  ///< of each walked point on the guide (kNone: not on it)
  std::vector<Eigen::Vector2d> points;
  std::vector<double> s;  ///< arc length at each point
  double length = 0.0;    ///< closing segment included when closed
  bool closed = false;
};

/// distance * (2 - cos(turn)) from `from` heading `heading` to `to`; infinite
/// for a step that does not go forwards.
inline double step_cost(const Eigen::Vector2d& from, const Eigen::Vector2d& heading,
                        const Eigen::Vector2d& to) noexcept {
  const Eigen::Vector2d v = to - from;
  const double l = v.norm();
  if (!(l > 0.0)) return std::numeric_limits<double>::infinity();
  const double c = v.dot(heading) / l;
  return c > 0.0 ? l * (2.0 - c) : std::numeric_limits<double>::infinity();
}

inline double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                     const Eigen::Vector2d& b, double* t_out = nullptr) noexcept {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  if (t_out) *t_out = t;
  return (a + t * ab - p).norm();
}

struct Walk {
  std::vector<std::size_t> path;
  bool closed = false;
};

/// The cheapest present point ahead of `p` within max_step (kNone when none):
/// radius doubling from r0; a candidate costs at least its distance, so once
/// the best cost is within the searched radius nothing outside can beat it.
inline std::size_t cheapest_step(const KdTree2d& tree, const Eigen::Vector2d& p, const Eigen::Vector2d& heading,
                                 double r0, double max_step, double* cost) {
  std::size_t best = KdTree2d::kNone;
  double best_cost = std::numeric_limits<double>::infinity();
  for (double r = std::min(r0, max_step);;) {
    tree.for_each_within(p, r, [&](std::size_t i, double) {
      const double c = step_cost(p, heading, tree.point(i));
      if (c < best_cost) {
        best_cost = c;
        best = i;
      }
    });
    if (best_cost <= r || r >= max_step) break;
    r = std::min(max_step, std::isfinite(best_cost) ? best_cost : 2.0 * r);
  }
  *cost = best_cost;
  return best;
}

/// Walks from `first` (see the header comment); visited points leave the tree.
inline Walk walk(KdTree2d& tree, std::size_t first, Eigen::Vector2d heading, bool may_close, double r0,
                 const BoundaryOrderOptions& o) {
  Walk w;
  w.path.push_back(first);
  tree.remove(first);
  const Eigen::Vector2d origin = tree.point(first);
  Eigen::Vector2d p = origin;
  double travelled = 0.0;
  const double sweep = 0.25 * o.max_lane_width_m;
  std::vector<std::size_t> passed;
  for (;;) {
    double cost = 0.0;
    const std::size_t next = cheapest_step(tree, p, heading, r0, o.max_step_m, &cost);
    if (may_close && w.path.size() >= 3) {
      const double back = (origin - p).norm();
      const double close_cost = step_cost(p, heading, origin);
      if (back <= o.max_step_m && 4.0 * back <= travelled && std::isfinite(close_cost) && close_cost <= cost) {
        w.closed = true;
        break;
      }
    }
    if (next == KdTree2d::kNone) break;
    const Eigen::Vector2d q = tree.point(next);
    tree.remove(next);
    const double step = (q - p).norm();
    passed.clear();
    tree.for_each_within(0.5 * (p + q), 0.5 * step, [&](std::size_t i, double) {
      if (point_segment_distance(tree.point(i), p, q) <= sweep) passed.push_back(i);
    });
    for (std::size_t i : passed) tree.remove(i);
    travelled += step;
    heading = (q - p) / step;
    p = q;
    w.path.push_back(next);
  }
  return w;
}

/// Removes the present points within `radius` of the path's points.
inline void attach(KdTree2d& tree, const std::vector<std::size_t>& path, std::size_t from, double radius) {
  std::vector<std::size_t> near;
  for (std::size_t k = from; k < path.size(); ++k) {
    near.clear();
    tree.for_each_within(tree.point(path[k]), radius, [&](std::size_t i, double) { near.push_back(i); });
    for (std::size_t i : near) tree.remove(i);
  }
}

/// Twice the median nearest-neighbour distance (over at most ~1000 points): the first search radius.
inline double typical_spacing(const KdTree2d& tree, double max_step) {
  std::vector<double> d;
  const std::size_t stride = std::max<std::size_t>(1, tree.size() / 1024);
  for (std::size_t i = 0; i < tree.size(); i += stride) {
    double d2 = 0.0;
    if (tree.nearest_except(tree.point(i), i, &d2) != KdTree2d::kNone) d.push_back(std::sqrt(d2));
  }
  if (d.empty()) return max_step;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return std::clamp(2.0 * d[d.size() / 2], 1e-3, max_step);
}

/// The walk over `pts` from `first` heading `heading`, backwards too unless it
/// closes, then over what it never reached.
inline Guide make_guide(const std::vector<Eigen::Vector2d>& pts, std::size_t first, Eigen::Vector2d heading,
                        const BoundaryOrderOptions& o) {
  KdTree2d tree(pts);
  const double r0 = typical_spacing(tree, o.max_step_m);
  const Walk forward = walk(tree, first, heading, true, r0, o);
  std::vector<std::size_t> path;
  if (!forward.closed) {
    const Walk back = walk(tree, first, -heading, false, r0, o);
    path.assign(back.path.rbegin(), back.path.rend() - 1);
  }
  path.insert(path.end(), forward.path.begin(), forward.path.end());
  const double attach_radius = 0.5 * o.max_lane_width_m;
  if (tree.alive() > 0) attach(tree, path, 0, attach_radius);
  bool pieces = false;
  while (tree.alive() > 0) {
    const Eigen::Vector2d end = pts[path.back()];
    const std::size_t next = tree.nearest(end);
    const Eigen::Vector2d d = pts[next] - end;
    const Walk more = walk(tree, next, d.norm() > 0.0 ? Eigen::Vector2d(d.normalized()) : heading, false, r0, o);
    const std::size_t from = path.size();
    path.insert(path.end(), more.path.begin(), more.path.end());
    attach(tree, path, from, attach_radius);
    pieces = true;
  }
  Guide g;
  g.closed = forward.closed && !pieces;
  g.points.reserve(path.size());
  g.position.assign(pts.size(), KdTree2d::kNone);
  for (std::size_t k = 0; k < path.size(); ++k) {
    g.position[path[k]] = k;
    g.points.push_back(pts[path[k]]);
  }
  g.s.assign(g.points.size(), 0.0);
  for (std::size_t k = 1; k < g.points.size(); ++k) g.s[k] = g.s[k - 1] + (g.points[k] - g.points[k - 1]).norm();
  g.length = g.s.empty() ? 0.0 : g.s.back();
  if (g.closed) g.length += (g.points.front() - g.points.back()).norm();
  return g;
}

/// Arc length along the guide of p, projected onto the guide's segments next
/// to guide point k.
inline double arc_length_near(const Guide& g, std::size_t k, const Eigen::Vector2d& p) {
  const std::size_t n = g.points.size();
  if (n < 2) return 0.0;
  double best = std::numeric_limits<double>::infinity(), s = g.s[k];
  auto segment = [&](std::size_t a) {  // segment a -> a + 1 (the closing one when a = n - 1)
    const std::size_t b = (a + 1) % n;
    double t = 0.0;
    const double d = point_segment_distance(p, g.points[a], g.points[b], &t);
    if (d < best) {
      best = d;
      const double len = b == 0 ? g.length - g.s[a] : g.s[b] - g.s[a];
      s = g.s[a] + t * len;
    }
  };
  if (k > 0) segment(k - 1);
  else if (g.closed) segment(n - 1);
  if (k + 1 < n || g.closed) segment(k);
  if (g.closed && s >= g.length) s -= g.length;
  return s;
}

/// Indices of `pts` sorted by their arc length along the guide. anchor[i] is
/// the walked point that locates pts[i] on the guide (its gate's midpoint, or
/// the cone itself when it is walked; kNone: none), anchor_at[i] its position,
/// used to find the guide nearby when the anchor is not on the guide.
inline std::vector<std::size_t> sort_along(const Guide& g, const std::vector<Eigen::Vector2d>& pts,
                                           const std::vector<std::size_t>& anchor,
                                           const std::vector<Eigen::Vector2d>& anchor_at) {
  KdTree2d guide_tree;
  bool tree_built = false;
  std::vector<double> key(pts.size(), 0.0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::size_t k = anchor[i] == KdTree2d::kNone ? KdTree2d::kNone : g.position[anchor[i]];
    if (k == KdTree2d::kNone) {
      if (!tree_built) guide_tree = KdTree2d(g.points);
      tree_built = true;
      k = guide_tree.nearest(anchor_at[i]);
    }
    key[i] = arc_length_near(g, k, pts[i]);
  }
  std::vector<std::size_t> order(pts.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  return order;
}

/// One boundary alone: walked over its own cones from the one nearest the start.
inline std::vector<std::size_t> order_alone(const std::vector<Eigen::Vector2d>& pts, const Pose2d& start,
                                            const BoundaryOrderOptions& o, bool* closed) {
  if (pts.empty()) return {};
  const KdTree2d tree(pts);
  const std::size_t first = tree.nearest(start.translation());
  const Guide g = make_guide(pts, first, Eigen::Vector2d(std::cos(start.yaw), std::sin(start.yaw)), o);
  if (closed) *closed = g.closed;
  std::vector<std::size_t> self(pts.size());
  std::iota(self.begin(), self.end(), std::size_t{0});
  return sort_along(g, pts, self, pts);
}

}  // namespace detail

/// Orders both boundaries along the lane (see the header comment). `start`
/// places the first gate (its heading is used only for a boundary walked alone).
inline BoundaryOrder order_boundaries(const std::vector<Eigen::Vector2d>& left,
                                      const std::vector<Eigen::Vector2d>& right, const Pose2d& start,
                                      const BoundaryOrderOptions& o = {}) {
  BoundaryOrder out;
  const double w2 = o.max_lane_width_m * o.max_lane_width_m;
  std::vector<std::pair<std::size_t, std::size_t>> gates;
  std::vector<std::size_t> left_partner(left.size(), KdTree2d::kNone), right_partner(right.size(), KdTree2d::kNone);
  if (!left.empty() && !right.empty()) {
    const KdTree2d lt(left), rt(right);
    double d2 = 0.0;
    for (std::size_t i = 0; i < left.size(); ++i)
      if (const std::size_t j = rt.nearest(left[i], &d2); d2 <= w2) gates.emplace_back(i, left_partner[i] = j);
    for (std::size_t j = 0; j < right.size(); ++j)
      if (const std::size_t i = lt.nearest(right[j], &d2); d2 <= w2) gates.emplace_back(right_partner[j] = i, j);
  }
  if (gates.empty()) {
    bool closed_left = false, closed_right = false;
    out.left = detail::order_alone(left, start, o, &closed_left);
    out.right = detail::order_alone(right, start, o, &closed_right);
    out.closed = (left.empty() || closed_left) && (right.empty() || closed_right) && !(left.empty() && right.empty());
    return out;
  }
  std::sort(gates.begin(), gates.end());
  gates.erase(std::unique(gates.begin(), gates.end()), gates.end());
  std::vector<Eigen::Vector2d> mid;
  mid.reserve(gates.size());
  for (const auto& [i, j] : gates) mid.push_back(0.5 * (left[i] + right[j]));
  const KdTree2d mid_tree(mid);
  const std::size_t first = mid_tree.nearest(start.translation());
  // Blue on the left: forward = (blue - yellow) turned by -90 degrees.
  const Eigen::Vector2d across = left[gates[first].first] - right[gates[first].second];
  const Eigen::Vector2d heading = across.norm() > 0.0 ? Eigen::Vector2d(across.y(), -across.x()).normalized()
                                                      : Eigen::Vector2d(std::cos(start.yaw), std::sin(start.yaw));
  const detail::Guide g = detail::make_guide(mid, first, heading, o);
  out.closed = g.closed;
  // Each cone's anchor: its own gate's midpoint (gates are sorted: binary search).
  auto gate_of = [&](std::size_t i, std::size_t j) {
    if (i == KdTree2d::kNone || j == KdTree2d::kNone) return KdTree2d::kNone;
    const auto it = std::lower_bound(gates.begin(), gates.end(), std::pair{i, j});
    return static_cast<std::size_t>(it - gates.begin());
  };
  auto anchors = [&](const std::vector<Eigen::Vector2d>& pts, bool is_left, std::vector<std::size_t>& gate,
                     std::vector<Eigen::Vector2d>& at) {
    gate.resize(pts.size());
    at.resize(pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
      gate[k] = is_left ? gate_of(k, left_partner[k]) : gate_of(right_partner[k], k);
      at[k] = gate[k] == KdTree2d::kNone ? pts[k] : mid[gate[k]];
    }
  };
  std::vector<std::size_t> gate;
  std::vector<Eigen::Vector2d> at;
  anchors(left, true, gate, at);
  out.left = detail::sort_along(g, left, gate, at);
  anchors(right, false, gate, at);
  out.right = detail::sort_along(g, right, gate, at);
  return out;
}

/// The cones of both boundaries to follow: indices into Track::of(blue) and
/// Track::of(yellow), cones listed twice left out (the first listed kept), in
/// driving order.
struct BoundaryLists {
  std::vector<std::size_t> left;
  std::vector<std::size_t> right;
  bool left_reordered = false;   ///< the file's blue list was not in driving order
  bool right_reordered = false;  ///< the file's yellow list was not in driving order
  bool lane_closed = false;      ///< the walk along the lane closed on itself
};

namespace detail {
/// Indices of the cones of class c that are not a repeat of an earlier one.
inline std::vector<std::size_t> first_occurrences(const Track& track, ConeColor c, double duplicate_distance_m) {
  const auto original = duplicate_of(track.positions(c), duplicate_distance_m);
  std::vector<std::size_t> keep;
  keep.reserve(original.size());
  for (std::size_t i = 0; i < original.size(); ++i)
    if (original[i] == KdTree2d::kNone) keep.push_back(i);
  return keep;
}
}  // namespace detail

/// Keeps each boundary's list as it is unless the derived driving order is
/// shorter: a list in driving order (starting anywhere on a closed track, in
/// either direction) is the shortest path through its cones; a shuffled or
/// rotated one zig-zags or jumps.
inline BoundaryLists boundary_lists(const Track& track,
                                    double duplicate_distance_m = GeometryLimits{}.duplicate_distance_m,
                                    const BoundaryOrderOptions& o = {}) {
  BoundaryLists out;
  const auto li = detail::first_occurrences(track, ConeColor::blue, duplicate_distance_m);
  const auto ri = detail::first_occurrences(track, ConeColor::yellow, duplicate_distance_m);
  auto positions = [](const std::vector<Coned>& cones, const std::vector<std::size_t>& idx) {
    std::vector<Eigen::Vector2d> p;
    p.reserve(idx.size());
    for (std::size_t i : idx) p.push_back(cones[i].position);
    return p;
  };
  const auto lp = positions(track.of(ConeColor::blue), li), rp = positions(track.of(ConeColor::yellow), ri);
  const BoundaryOrder order = order_boundaries(lp, rp, track.start, o);
  out.lane_closed = order.closed;
  const bool closed = track.closed || order.closed;
  auto choose = [&](const std::vector<std::size_t>& idx, const std::vector<Eigen::Vector2d>& pts,
                    const std::vector<std::size_t>& perm, bool& reordered) {
    if (pts.size() < 3 || perm.size() != pts.size()) return idx;
    std::vector<Eigen::Vector2d> sorted;
    sorted.reserve(pts.size());
    for (std::size_t k : perm) sorted.push_back(pts[k]);
    const double derived = polyline_length(sorted, closed);
    if (!(polyline_length(pts, closed) > derived * (1.0 + 1e-9) + 1e-9)) return idx;
    reordered = true;
    std::vector<std::size_t> mapped;
    mapped.reserve(perm.size());
    for (std::size_t k : perm) mapped.push_back(idx[k]);
    return mapped;
  };
  out.left = choose(li, lp, order.left, out.left_reordered);
  out.right = choose(ri, rp, order.right, out.right_reordered);
  return out;
}

/// A track with duplicates merged and blue/yellow in driving order.
struct OrderedTrack {
  Track track;
  std::size_t duplicates_merged = 0;
  bool left_reordered = false;   ///< the file's blue list was not in driving order
  bool right_reordered = false;  ///< the file's yellow list was not in driving order
  bool lane_closed = false;      ///< the walk along the lane closed on itself
};

/// The track with boundary_lists() applied and duplicates of the other classes merged.
inline OrderedTrack order_track(const Track& track, double duplicate_distance_m = GeometryLimits{}.duplicate_distance_m,
                                const BoundaryOrderOptions& o = {}) {
  const BoundaryLists lists = boundary_lists(track, duplicate_distance_m, o);
  OrderedTrack out;
  out.track = track;
  for (auto [color, idx] : {std::pair{ConeColor::blue, &lists.left}, std::pair{ConeColor::yellow, &lists.right}}) {
    std::vector<Coned> picked;
    picked.reserve(idx->size());
    for (std::size_t i : *idx) picked.push_back(track.of(color)[i]);
    out.duplicates_merged += track.count(color) - picked.size();
    out.track.of(color) = std::move(picked);
  }
  for (ConeColor c : {ConeColor::orange_small, ConeColor::orange_big, ConeColor::unknown}) {
    Track one;
    one.of(c) = std::move(out.track.of(c));
    out.duplicates_merged += merge_duplicate_cones(one, duplicate_distance_m);
    out.track.of(c) = std::move(one.of(c));
  }
  out.left_reordered = lists.left_reordered;
  out.right_reordered = lists.right_reordered;
  out.lane_closed = lists.lane_closed;
  return out;
}

}  // namespace fsd
