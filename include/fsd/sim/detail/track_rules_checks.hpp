// SPDX-License-Identifier: MIT
#pragma once
// One function per rule of the track rules checker (fsd/sim/track_rules.hpp,
// which documents how each rule is formalised). Each reads the two prepared
// boundaries and adds its violations and measurements to the report.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "fsd/core/geometry_checks.hpp"
#include "fsd/core/kd_tree.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/detail/segment_grid.hpp"
#include "fsd/sim/detail/track_geometry.hpp"
#include "fsd/sim/detail/track_rules_boundary.hpp"
#include "fsd/sim/track_rules_types.hpp"

namespace fsd::sim::detail {

inline std::string format_violation(TrackRule rule, const char* what, double measured, const char* op, double limit,
                                    P2 at) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %s %.2f m %s %.2f m at (%.2f, %.2f)", std::string(to_string(rule)).c_str(),
                what, measured, op, limit, at.x, at.y);
  return buf;
}

class ReportBuilder {
 public:
  ReportBuilder(TrackRulesReport& report, std::size_t cap) : report_(report), cap_(cap) {}
  void add(TrackRule rule, const char* what, double measured, const char* op, double limit, P2 at) {
    push(rule, format_violation(rule, what, measured, op, limit, at), measured, limit, at);
  }
  /// A violation with a free-form message (prefixed with the rule name).
  void add_message(TrackRule rule, const std::string& message, double measured, double limit, P2 at) {
    push(rule, std::string(to_string(rule)) + ": " + message, measured, limit, at);
  }
  TrackRulesReport& report() { return report_; }

 private:
  void push(TrackRule rule, std::string message, double measured, double limit, P2 at) {
    auto& n = report_.counts[static_cast<std::size_t>(rule)];
    if (n++ >= cap_) return;
    TrackViolation v;
    v.rule = rule;
    v.message = std::move(message);
    v.measured = measured;
    v.limit = limit;
    v.location = Eigen::Vector2d(at.x, at.y);
    report_.violations.push_back(std::move(v));
  }
  TrackRulesReport& report_;
  std::size_t cap_;
};

/// Calls fn(first, length) for every maximal run of consecutive indices where
/// pred(i) holds; on a closed boundary a run may wrap around the end.
template <typename Pred, typename Fn>
void for_each_run(std::size_t n, bool closed, Pred pred, Fn fn) {
  if (n == 0) return;
  std::size_t start = 0;
  if (closed) {
    std::size_t k = 0;
    while (k < n && pred(k)) ++k;
    if (k == n) {
      fn(std::size_t{0}, n);
      return;
    }
    start = (k + 1) % n;  // first index after a non-member: runs never straddle it
  }
  std::size_t i = 0;
  while (i < n) {
    const std::size_t idx = (start + i) % n;
    if (!pred(idx)) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    while (i + len < n && pred((start + i + len) % n)) ++len;
    fn(idx, len);
    i += len;
  }
}

inline P2 to_p2(const Pose2d& pose) { return {pose.x, pose.y}; }
inline P2 to_p2(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

using Sides = std::array<Boundary, 2>;
inline constexpr const char* kSideName[2] = {"left (blue)", "right (yellow)"};

/// invalid_value: every cone coordinate finite and within the extent. False
/// when any is not (nothing else is meaningful then).
inline bool check_values(const Track& track, const TrackRulesOptions& o, ReportBuilder& out) {
  bool ok = true;
  for (const auto& side : track.cones)
    for (const auto& c : side) {
      const bool finite = c.position.allFinite();
      if (finite && c.position.cwiseAbs().maxCoeff() <= o.geometry.max_abs_coordinate_m) continue;
      ok = false;
      out.add_message(TrackRule::invalid_value,
                      std::string(to_string(c.color)) + " cone coordinate is " +
                          (finite ? "outside +-" + fsd::detail::format_number(o.geometry.max_abs_coordinate_m) + " m"
                                 : "not finite"),
                      std::numeric_limits<double>::quiet_NaN(), 0.0, {0.0, 0.0});
    }
  return ok;
}

/// missing_boundary and the closed flag. False when a boundary is missing.
inline bool check_boundaries_present(const Track& track, const TrackRulesOptions& o, ReportBuilder& out) {
  const auto min_cones = static_cast<std::size_t>(o.min_boundary_cones);
  bool ok = true;
  for (int k = 0; k < 2; ++k) {
    const std::size_t have = track.count(k == 0 ? ConeColor::blue : ConeColor::yellow);
    if (have >= min_cones) continue;
    ok = false;
    out.add_message(TrackRule::missing_boundary,
                    std::string(kSideName[k]) + " boundary has " + std::to_string(have) + " cones, needs at least " +
                        std::to_string(min_cones),
                    static_cast<double>(have), static_cast<double>(min_cones), to_p2(track.start));
  }
  if (!track.closed)
    out.add_message(TrackRule::closed_loop, "track is not flagged closed (autocross/trackdrive need a closed loop)",
                    0.0, 1.0, to_p2(track.start));
  return ok;
}

/// Longest piece of segment a-c between the orange cones within the bridge
/// distance of it (start-line cones replace boundary cones).
inline double bridged_gap(P2 a, P2 c, const KdTree2d& orange, double bridge) {
  const double len = dist(a, c);
  if (orange.size() == 0) return len;
  std::vector<double> ts{0.0, 1.0};
  const P2 ac = c - a;
  const double l2 = dot(ac, ac);
  const P2 mid = 0.5 * (a + c);
  orange.for_each_within({mid.x, mid.y}, 0.5 * len + bridge, [&](std::size_t i, double) {
    const P2 o{orange.point(i).x(), orange.point(i).y()};
    if (point_segment_distance(o, a, c) <= bridge) ts.push_back(std::clamp(dot(o - a, ac) / l2, 0.0, 1.0));
  });
  std::sort(ts.begin(), ts.end());
  double gap = 0.0;
  for (std::size_t t = 1; t < ts.size(); ++t) gap = std::max(gap, (ts[t] - ts[t - 1]) * std::sqrt(l2));
  return gap;
}

/// cone_gap, and closed_loop for the closing segments.
inline void check_cone_gaps(const Sides& sides, const Track& track, const TrackRulesOptions& o, ReportBuilder& out) {
  std::vector<Eigen::Vector2d> orange_pts;
  for (ConeColor c : {ConeColor::orange_big, ConeColor::orange_small})
    for (const auto& cone : track.of(c)) orange_pts.push_back(cone.position);
  const KdTree2d orange(std::move(orange_pts));
  double max_gap = 0.0;
  for (int k = 0; k < 2; ++k) {
    const Boundary& b = sides[k];
    for (std::size_t i = 0; i < b.segments(); ++i) {
      const P2 a = b.p[i], c = b.p[b.next(i)];
      double gap = dist(a, c);
      if (gap > o.max_cone_gap_m) gap = bridged_gap(a, c, orange, o.orange_bridge_distance_m);
      max_gap = std::max(max_gap, gap);
      if (gap <= o.max_cone_gap_m) continue;
      const P2 mid = 0.5 * (a + c);
      const bool closing = b.closed && i + 1 == b.n();
      const std::string what =
          std::string(kSideName[k]) + (closing ? " boundary does not close, closing gap" : " cone gap");
      out.add(closing ? TrackRule::closed_loop : TrackRule::cone_gap, what.c_str(), gap, ">", o.max_cone_gap_m, mid);
    }
  }
  out.report().max_cone_gap_m = max_gap;
}

/// Segment boxes of the boundaries, tagged with their side and index.
struct TaggedSegments {
  std::vector<SegmentGrid::Box> boxes;
  std::vector<std::pair<int, std::size_t>> tag;  ///< (side, segment index)
};

inline TaggedSegments segments_of(const Sides& sides, std::initializer_list<int> which) {
  TaggedSegments t;
  for (int k : which)
    for (std::size_t i = 0; i < sides[k].segments(); ++i) {
      const P2 a = sides[k].p[i], c = sides[k].p[sides[k].next(i)];
      t.boxes.push_back({{std::min(a.x, c.x), std::min(a.y, c.y)}, {std::max(a.x, c.x), std::max(a.y, c.y)}});
      t.tag.emplace_back(k, i);
    }
  return t;
}

inline double median_segment_length(const TaggedSegments& t) {
  std::vector<double> l;
  for (const auto& b : t.boxes) l.push_back(std::max(b.max.x - b.min.x, b.max.y - b.min.y));
  if (l.empty()) return 1.0;
  std::nth_element(l.begin(), l.begin() + static_cast<std::ptrdiff_t>(l.size() / 2), l.end());
  return l[l.size() / 2];
}

using SegmentPair = std::array<std::size_t, 4>;  ///< (side, segment, side, segment)

/// Intersecting segment pairs: [0] non-adjacent segments of one boundary
/// (self_intersection), [1] a left and a right segment (boundaries_cross); the
/// first `cap` of each in (side, i, side, j) order and how many there are (a
/// tangle can cross itself n^2 times). One segment grid for both.
struct Crossings {
  std::array<std::vector<SegmentPair>, 2> first;
  std::array<std::size_t, 2> total{};
};

inline Crossings find_crossings(const Sides& sides, std::size_t cap) {
  const TaggedSegments t = segments_of(sides, {0, 1});
  Crossings c;
  auto trim = [&](std::vector<SegmentPair>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(cap), v.end());
    v.resize(cap);
  };
  const std::size_t keep = std::min<std::size_t>(cap, std::numeric_limits<std::size_t>::max() / 8);
  const SegmentGrid grid(t.boxes, median_segment_length(t));
  grid.for_each_close_pair([&](std::size_t u, std::size_t v) {
    auto [ku, i] = t.tag[u];
    auto [kv, j] = t.tag[v];
    if (ku > kv || (ku == kv && i > j)) {
      std::swap(ku, kv);
      std::swap(i, j);
    }
    const Boundary& bu = sides[ku];
    const int rule = ku != kv ? 1 : (j >= i + 2 && !(bu.closed && i == 0 && j + 1 == bu.segments())) ? 0 : -1;
    if (rule < 0) return;  // the same or adjacent segments (also through the closure)
    const Boundary& bv = sides[kv];
    if (!segments_intersect(bu.p[i], bu.p[bu.next(i)], bv.p[j], bv.p[bv.next(j)])) return;
    ++c.total[rule];
    auto& list = c.first[rule];
    list.push_back({static_cast<std::size_t>(ku), i, static_cast<std::size_t>(kv), j});
    if (list.size() > 4 * keep) trim(list);
  });
  for (auto& list : c.first) {
    if (list.size() > cap) trim(list);
    std::sort(list.begin(), list.end());
  }
  return c;
}

/// self_intersection and boundaries_cross, listed in (i, j) order, all counted.
inline void check_crossings(const Sides& sides, std::size_t cap, ReportBuilder& out) {
  const Crossings c = find_crossings(sides, cap);
  for (const auto& f : c.first[0]) {
    const Boundary& b = sides[f[0]];
    const P2 x = segment_intersection_point(b.p[f[1]], b.p[b.next(f[1])], b.p[f[3]], b.p[b.next(f[3])]);
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s boundary crosses itself (segments %zu and %zu) at (%.2f, %.2f)",
                  kSideName[f[0]], f[1], f[3], x.x, x.y);
    out.add_message(TrackRule::self_intersection, buf, 1.0, 0.0, x);
  }
  for (const auto& f : c.first[1]) {
    const Boundary &l = sides[0], &r = sides[1];
    const P2 x = segment_intersection_point(l.p[f[1]], l.p[l.next(f[1])], r.p[f[3]], r.p[r.next(f[3])]);
    char buf[160];
    std::snprintf(buf, sizeof buf, "left segment %zu and right segment %zu cross at (%.2f, %.2f)", f[1], f[3], x.x,
                  x.y);
    out.add_message(TrackRule::boundaries_cross, buf, 1.0, 0.0, x);
  }
  for (int k = 0; k < 2; ++k) {  // count those not listed
    const TrackRule rule = k == 0 ? TrackRule::self_intersection : TrackRule::boundaries_cross;
    out.report().counts[static_cast<std::size_t>(rule)] += c.total[k] - c.first[k].size();
  }
}

/// lane_width: runs of cones narrower than the limit, one violation (the worst) per run.
inline void check_lane_width(Sides& sides, const TrackRulesOptions& o, ReportBuilder& out) {
  double min_width = std::numeric_limits<double>::infinity();
  const double width_limit = o.min_lane_width_m - o.lane_width_tolerance_m;
  for (int k = 0; k < 2; ++k) {
    Boundary& b = sides[k];
    for (double w : b.width) min_width = std::min(min_width, w);
    for_each_run(
        b.n(), b.closed, [&](std::size_t i) { return b.width[i] < width_limit; },
        [&](std::size_t first, std::size_t len) {
          std::size_t worst = first;
          for (std::size_t q = 0; q < len; ++q) {
            const std::size_t i = (first + q) % b.n();
            if (b.width[i] < b.width[worst]) worst = i;
          }
          out.add(TrackRule::lane_width, "lane width", b.width[worst], "<", width_limit, b.p[worst]);
        });
    // Unreachable opposite side (window found nothing): treat as unmeasured.
    for (double& w : b.width)
      if (!std::isfinite(w)) w = o.min_lane_width_m;
  }
  if (std::isfinite(min_width)) out.report().min_lane_width_m = min_width;
}

}  // namespace fsd::sim::detail
