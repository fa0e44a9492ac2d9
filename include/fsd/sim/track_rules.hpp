#pragma once
// Rules checker for autocross/trackdrive layouts (FS track rules, see
// docs/sim-tracks.md): lane width, cone spacing, straights, constant turns,
// hairpins, slaloms, lap length, closed loop, no self-intersection.
//
// How each rule is formalised (every limit is an option, defaults = rules):
//  * Boundaries are the blue (left) and yellow (right) cones in file order,
//    joined by straight segments (closed loop when `Track::closed`). Both sides
//    must run in the same direction (the checker aligns their starting points).
//  * lane_width: for every cone, the distance to the *opposite boundary
//    polyline* (point-to-segment, not cone-to-nearest-cone), restricted to the
//    part of that boundary within `lane_width_window_fraction` of the lap in
//    progress, so a different section of the track running nearby is not taken
//    for the opposite side. The minimum distance between two polylines is
//    attained at a vertex of one of them, so this is the exact narrowest gap.
//  * cone_gap: distance between consecutive cones of one boundary; orange cones
//    (start line, lanes) within `orange_bridge_distance_m` of the segment split it.
//  * closed_loop: the track must be flagged closed and each boundary's closing
//    segment (last -> first cone) must be no longer than `max_cone_gap_m`.
//  * Curvature at a cone: signed Menger curvature of the circle through the
//    cone and the nearest cones at least `curvature_window_m` before and after
//    it along its boundary (exact for cones on a circular arc).
//  * straight_length: a straight is a maximal run of consecutive cones whose
//    local radius (over `straight_curvature_window_m`, which averages cone
//    placement noise) exceeds `straight_min_radius_m`, extended at both ends
//    over the cones still straight on the short window; its length is the
//    boundary arc length from its first to its last cone plus half of the gap
//    to the turning cone at each end (where the turn starts is not known
//    better than one cone gap).
//  * hairpin_diameter: outside diameter of a turn at a cone = 2 R on the outer
//    boundary, 2 (R + w) on the inner boundary (w = local lane width); the
//    minimum over all turning cones must be >= the limit.
//  * constant_turn_diameter: lane-centre diameter at a turning cone is
//    2 R + w on the inner boundary, 2 R - w on the outer one; a run of turning
//    cones of one sign that are all wider than the limit and together sweep at
//    least `constant_turn_min_sweep_rad` is a violation (value: median diameter).
//  * lap_length: mean of the two closed boundary lengths.
//  * self_intersection / boundaries_cross: proper segment intersection tests
//    between non-adjacent segments of one boundary / between the two boundaries.
//  * slalom_spacing: `fsd::Track` has no slalom-cone class, so slaloms are
//    checked by check_slalom() on an explicit list of slalom cones.
// The checker does no I/O; it is O(n^2) in the cones per boundary (a few ms
// at most for a 300 m track with -O2).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/detail/track_geometry.hpp"

namespace fsd::sim {

/// Which rule a violation breaks.
enum class TrackRule : unsigned char {
  invalid_value = 0,       ///< NaN/Inf cone coordinate
  missing_boundary,        ///< fewer than `min_boundary_cones` blue or yellow cones
  closed_loop,             ///< not flagged closed, or a boundary does not close
  self_intersection,       ///< a boundary crosses itself
  boundaries_cross,        ///< left and right boundaries cross each other
  lane_width,              ///< lane narrower than the minimum
  cone_gap,                ///< consecutive boundary cones too far apart
  straight_length,         ///< straight longer than the maximum
  constant_turn_diameter,  ///< constant turn wider than the maximum diameter
  hairpin_diameter,        ///< turn tighter than the minimum outside diameter
  slalom_spacing,          ///< slalom cones not in line or spaced outside the range
  lap_length,              ///< lap length outside the range
};
inline constexpr std::size_t kTrackRuleCount = 12;

constexpr std::string_view to_string(TrackRule r) noexcept {
  switch (r) {
    case TrackRule::invalid_value: return "invalid_value";
    case TrackRule::missing_boundary: return "missing_boundary";
    case TrackRule::closed_loop: return "closed_loop";
    case TrackRule::self_intersection: return "self_intersection";
    case TrackRule::boundaries_cross: return "boundaries_cross";
    case TrackRule::lane_width: return "lane_width";
    case TrackRule::cone_gap: return "cone_gap";
    case TrackRule::straight_length: return "straight_length";
    case TrackRule::constant_turn_diameter: return "constant_turn_diameter";
    case TrackRule::hairpin_diameter: return "hairpin_diameter";
    case TrackRule::slalom_spacing: return "slalom_spacing";
    case TrackRule::lap_length: return "lap_length";
  }
  return "invalid";
}

struct TrackViolation {
  TrackRule rule = TrackRule::invalid_value;
  std::string message;  ///< "<rule>: <what> <measured> <op> <limit> at (x, y)"
  double measured = 0.0;
  double limit = 0.0;
  Eigen::Vector2d location = Eigen::Vector2d::Zero();
};

/// Limits and measurement parameters; defaults are the FS track rules.
struct TrackRulesOptions {
  double min_lane_width_m = 3.0;    ///< rules: lane >= 3 m
  /// Cone placement tolerance on the lane width: a lane is accepted down to
  /// min_lane_width_m - this (EUFS comp_2021's hairpin tips measure 2.93 m).
  double lane_width_tolerance_m = 0.1;
  /// Rules: cones "about every 5 m"; +10 % for surveyed layouts (FSG19 has 5.31 m).
  double max_cone_gap_m = 5.5;
  double orange_bridge_distance_m = 1.0;  ///< orange cone this close to a gap splits it
  double max_straight_m = 80.0;           ///< rules: straights <= 80 m
  double straight_min_radius_m = 100.0;   ///< boundary radius above this counts as straight
  double max_constant_turn_diameter_m = 50.0;  ///< rules: constant turns <= 50 m diameter
  /// A turn counts as "constant" (and is checked) when it sweeps at least this.
  double constant_turn_min_sweep_rad = std::numbers::pi / 2.0;
  double min_hairpin_outside_diameter_m = 9.0;  ///< rules: hairpins >= 9 m outside diameter
  double min_slalom_spacing_m = 7.5;            ///< rules: slalom cones 7.5-12 m apart
  double max_slalom_spacing_m = 12.0;
  double slalom_line_tolerance_m = 0.5;  ///< slalom cones within this of their fitted line
  double min_lap_length_m = 200.0;       ///< rules: lap length typically 200-500 m
  double max_lap_length_m = 500.0;
  double curvature_window_m = 3.0;       ///< arc distance to the cones of the curvature circle
  double straight_curvature_window_m = 8.0;  ///< same, for finding straights (averages noise)
  double lane_width_window_fraction = 0.2;  ///< opposite boundary searched within +-this of the lap
  int min_boundary_cones = 3;               ///< fewer blue or yellow cones = missing boundary
  std::size_t max_violations_per_rule = 20;  ///< further ones are counted, not listed

  bool valid(std::string* why) const {
    auto fail = [&](const char* msg) {
      if (why) *why = msg;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(min_lane_width_m)) return fail("min_lane_width_m must be finite and > 0");
    if (!(std::isfinite(lane_width_tolerance_m) && lane_width_tolerance_m >= 0.0 &&
          lane_width_tolerance_m < min_lane_width_m))
      return fail("lane_width_tolerance_m must be finite, >= 0 and < min_lane_width_m");
    if (!pos(max_cone_gap_m)) return fail("max_cone_gap_m must be finite and > 0");
    if (!(std::isfinite(orange_bridge_distance_m) && orange_bridge_distance_m >= 0.0))
      return fail("orange_bridge_distance_m must be finite and >= 0");
    if (!pos(max_straight_m)) return fail("max_straight_m must be finite and > 0");
    if (!pos(straight_min_radius_m)) return fail("straight_min_radius_m must be finite and > 0");
    if (!pos(max_constant_turn_diameter_m))
      return fail("max_constant_turn_diameter_m must be finite and > 0");
    if (!(std::isfinite(constant_turn_min_sweep_rad) && constant_turn_min_sweep_rad > 0.0 &&
          constant_turn_min_sweep_rad <= 2.0 * std::numbers::pi))
      return fail("constant_turn_min_sweep_rad must be in (0, 2 pi]");
    if (!pos(min_hairpin_outside_diameter_m))
      return fail("min_hairpin_outside_diameter_m must be finite and > 0");
    if (!(min_hairpin_outside_diameter_m <= max_constant_turn_diameter_m))
      return fail("min_hairpin_outside_diameter_m must be <= max_constant_turn_diameter_m");
    if (!pos(min_slalom_spacing_m) || !pos(max_slalom_spacing_m) ||
        !(min_slalom_spacing_m <= max_slalom_spacing_m))
      return fail("slalom spacing needs 0 < min_slalom_spacing_m <= max_slalom_spacing_m");
    if (!(std::isfinite(slalom_line_tolerance_m) && slalom_line_tolerance_m >= 0.0))
      return fail("slalom_line_tolerance_m must be finite and >= 0");
    if (!pos(min_lap_length_m) || !pos(max_lap_length_m) ||
        !(min_lap_length_m <= max_lap_length_m))
      return fail("lap length needs 0 < min_lap_length_m <= max_lap_length_m");
    if (!pos(curvature_window_m)) return fail("curvature_window_m must be finite and > 0");
    if (!pos(straight_curvature_window_m))
      return fail("straight_curvature_window_m must be finite and > 0");
    if (!(std::isfinite(lane_width_window_fraction) && lane_width_window_fraction > 0.0 &&
          lane_width_window_fraction <= 0.5))
      return fail("lane_width_window_fraction must be in (0, 0.5]");
    if (min_boundary_cones < 2) return fail("min_boundary_cones must be >= 2");
    if (max_violations_per_rule < 1) return fail("max_violations_per_rule must be >= 1");
    return true;
  }
};

/// The checker's verdict plus what it measured (NaN when not measurable).
struct TrackRulesReport {
  std::vector<TrackViolation> violations;
  std::array<std::size_t, kTrackRuleCount> counts{};  ///< per rule, including unlisted ones
  double lap_length_m = std::numeric_limits<double>::quiet_NaN();
  double min_lane_width_m = std::numeric_limits<double>::quiet_NaN();
  double max_cone_gap_m = std::numeric_limits<double>::quiet_NaN();
  double longest_straight_m = std::numeric_limits<double>::quiet_NaN();
  double min_outside_diameter_m = std::numeric_limits<double>::quiet_NaN();

  bool ok() const noexcept { return violations.empty(); }
  std::size_t count(TrackRule r) const noexcept { return counts[static_cast<std::size_t>(r)]; }
  bool has(TrackRule r) const noexcept { return count(r) > 0; }
  /// One line per violation (for apps and test failure messages).
  std::string summary() const {
    if (ok()) return "all track rules met";
    std::string s;
    for (const auto& v : violations) {
      if (!s.empty()) s += '\n';
      s += v.message;
    }
    return s;
  }
};

namespace detail {

inline std::string format_violation(TrackRule rule, const char* what, double measured,
                                    const char* op, double limit, P2 at) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %s %.2f m %s %.2f m at (%.2f, %.2f)",
                std::string(to_string(rule)).c_str(), what, measured, op, limit, at.x, at.y);
  return buf;
}

class ReportBuilder {
 public:
  ReportBuilder(TrackRulesReport& report, std::size_t cap) : report_(report), cap_(cap) {}
  void add(TrackRule rule, const char* what, double measured, const char* op, double limit,
           P2 at) {
    auto& n = report_.counts[static_cast<std::size_t>(rule)];
    if (n++ >= cap_) return;
    TrackViolation v;
    v.rule = rule;
    v.message = format_violation(rule, what, measured, op, limit, at);
    v.measured = measured;
    v.limit = limit;
    v.location = Eigen::Vector2d(at.x, at.y);
    report_.violations.push_back(std::move(v));
  }
  /// A violation with a free-form message (prefixed with the rule name).
  void add_message(TrackRule rule, const std::string& message, double measured, double limit,
                   P2 at) {
    auto& n = report_.counts[static_cast<std::size_t>(rule)];
    if (n++ >= cap_) return;
    TrackViolation v;
    v.rule = rule;
    v.message = std::string(to_string(rule)) + ": " + message;
    v.measured = measured;
    v.limit = limit;
    v.location = Eigen::Vector2d(at.x, at.y);
    report_.violations.push_back(std::move(v));
  }

 private:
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

/// One boundary with per-cone measurements.
struct Boundary {
  std::vector<P2> p;
  std::vector<double> s;  ///< cumulative arc length at each cone
  double length = 0.0;    ///< including the closing segment when closed
  bool closed = false;
  std::vector<double> kappa;  ///< signed curvature (left turn > 0)
  std::vector<double> turn;   ///< signed turning angle at the cone
  std::vector<double> width;  ///< distance to the opposite boundary
  std::vector<double> seg_kappa;  ///< curvature of segment i (cone i -> i+1), arc interpolation

  std::size_t n() const { return p.size(); }
  std::size_t next(std::size_t i) const { return (i + 1) % p.size(); }
  std::size_t prev(std::size_t i) const { return (i + p.size() - 1) % p.size(); }
  /// Arc length from cone a forward to cone b.
  double arc(std::size_t a, std::size_t b) const {
    const double d = s[b] - s[a];
    return d >= 0.0 ? d : d + length;
  }
  /// Number of segments (closing one included when closed).
  std::size_t segments() const { return closed ? n() : (n() > 0 ? n() - 1 : 0); }
};

inline Boundary make_boundary(const std::vector<Coned>& cones, bool closed) {
  Boundary b;
  b.closed = closed && cones.size() >= 3;
  b.p.reserve(cones.size());
  for (const auto& c : cones) b.p.push_back({c.position.x(), c.position.y()});
  b.s = cumulative_length(b.p);
  b.length = b.s.empty() ? 0.0 : b.s.back();
  if (b.closed) b.length += dist(b.p.back(), b.p.front());
  return b;
}

inline void compute_curvature(Boundary& b, double window) {
  const std::size_t n = b.n();
  b.kappa.assign(n, 0.0);
  b.turn.assign(n, 0.0);
  if (n < 3) return;
  for (std::size_t i = 0; i < n; ++i) {
    if (!b.closed && (i == 0 || i + 1 == n)) continue;
    // Neighbours at least `window` away along the boundary (at most n/2 steps).
    std::size_t j = i, k = i;
    double dj = 0.0, dk = 0.0;
    for (std::size_t step = 0; step < n / 2 && dj < window; ++step) {
      if (!b.closed && j == 0) break;
      const std::size_t pj = b.prev(j);
      dj += dist(b.p[pj], b.p[j]);
      j = pj;
    }
    for (std::size_t step = 0; step < n / 2 && dk < window; ++step) {
      if (!b.closed && k + 1 == n) break;
      const std::size_t nk = b.next(k);
      dk += dist(b.p[k], b.p[nk]);
      k = nk;
    }
    if (j != i && k != i && j != k) b.kappa[i] = menger_curvature(b.p[j], b.p[i], b.p[k]);
    const P2 d0 = b.p[i] - b.p[b.prev(i)], d1 = b.p[b.next(i)] - b.p[i];
    if (norm(d0) > 0.0 && norm(d1) > 0.0) b.turn[i] = std::atan2(cross(d0, d1), dot(d0, d1));
  }
}

/// Curvature of each segment for the circular-arc interpolation of the
/// boundary: the mean of the Menger curvatures (immediate neighbours) at its ends.
inline void compute_segment_curvature(Boundary& b) {
  const std::size_t n = b.n();
  b.seg_kappa.assign(n, 0.0);
  if (n < 3) return;
  std::vector<double> k(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!b.closed && (i == 0 || i + 1 == n)) continue;
    k[i] = menger_curvature(b.p[b.prev(i)], b.p[i], b.p[b.next(i)]);
  }
  for (std::size_t i = 0; i < b.segments(); ++i) b.seg_kappa[i] = 0.5 * (k[i] + k[b.next(i)]);
}

/// Fills a.width with the windowed distance from each cone of `a` to `other`.
inline void compute_width(Boundary& a, const Boundary& other, double window_fraction) {
  const std::size_t n = a.n();
  a.width.assign(n, std::numeric_limits<double>::infinity());
  const std::size_t m = other.segments();
  if (n == 0 || m == 0) return;
  const double la = a.length > 0.0 ? a.length : 1.0;
  const double lo = other.length > 0.0 ? other.length : 1.0;
  // Align the starts: the opposite cone nearest to a's first cone is fraction 0.
  std::size_t o0 = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < other.n(); ++j) {
    const double d = dist(a.p[0], other.p[j]);
    if (d < best) {
      best = d;
      o0 = j;
    }
  }
  const bool cyclic = a.closed && other.closed;
  // Fractions of the lap at both ends of every opposite segment, aligned to o0.
  std::vector<double> f0(m), f1(m);
  for (std::size_t j = 0; j < m; ++j) {
    f0[j] = cyclic ? other.arc(o0, j) / lo : (other.s[j] - other.s[o0]) / lo;
    f1[j] = f0[j] + dist(other.p[j], other.p[other.next(j)]) / lo;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double fi = a.s[i] / la;
    double w = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < m; ++j) {
      double df = std::abs(fi - f0[j]);
      double df1 = std::abs(fi - f1[j]);
      if (cyclic) {
        df = std::min(df, 1.0 - df);
        df1 = std::min(df1, std::abs(1.0 - df1));
      }
      if (df > window_fraction && df1 > window_fraction) continue;
      w = std::min(w, point_arc_distance(a.p[i], other.p[j], other.p[other.next(j)],
                                         other.seg_kappa[j]));
    }
    a.width[i] = w;
  }
}

/// Side of `other` as seen along `b` in its stored order: +1 when most of
/// b's cones have the nearest cone of `other` on their left.
inline int side_of(const Boundary& b, const Boundary& other) {
  int votes = 0;
  for (std::size_t i = 0; i + 1 < b.n() || (b.closed && i < b.n()); ++i) {
    const P2 a = b.p[i], c = b.p[b.next(i)];
    const P2 mid = 0.5 * (a + c);
    double best = std::numeric_limits<double>::infinity();
    P2 near{};
    for (const P2& q : other.p) {
      const double d = dist(q, mid);
      if (d < best) {
        best = d;
        near = q;
      }
    }
    const double cr = cross(c - a, near - a);
    votes += cr > 0.0 ? 1 : (cr < 0.0 ? -1 : 0);
  }
  return votes >= 0 ? 1 : -1;
}

inline void reverse_boundary(Boundary& b) {
  std::reverse(b.p.begin(), b.p.end());
  const double closing = b.closed ? b.length - b.s.back() : 0.0;
  b.s = cumulative_length(b.p);
  b.length = b.s.back() + closing;
}

/// Puts both boundaries in driving order: the right boundary lies to the right
/// of the left one's direction, and the left to the left of the right one's.
inline void orient_boundaries(Boundary& left, Boundary& right) {
  if (left.n() < 2 || right.n() < 2) return;
  if (side_of(left, right) > 0) reverse_boundary(left);
  if (side_of(right, left) < 0) reverse_boundary(right);
}

inline P2 to_p2(const Pose2d& pose) { return {pose.x, pose.y}; }

}  // namespace detail

/// Checks a closed autocross/trackdrive layout against the track rules.
/// Returns an error only for invalid options; a bad track is a report with
/// violations (NaN coordinates are an `invalid_value` violation).
inline Expected<TrackRulesReport> check_track_rules(const Track& track,
                                                    const TrackRulesOptions& options = {}) {
  using namespace detail;
  std::string why;
  if (!options.valid(&why))
    return Status(StatusCode::invalid_argument, "TrackRulesOptions: " + why);
  TrackRulesReport report;
  ReportBuilder out(report, options.max_violations_per_rule);

  // Invalid values first: nothing else is meaningful with NaN coordinates.
  bool finite = true;
  for (const auto& side : track.cones)
    for (const auto& c : side)
      if (!c.position.allFinite()) {
        finite = false;
        out.add_message(TrackRule::invalid_value,
                        std::string(to_string(c.color)) + " cone coordinate is not finite",
                        std::numeric_limits<double>::quiet_NaN(), 0.0, {0.0, 0.0});
      }
  if (!finite) return report;

  const auto& blue = track.of(ConeColor::blue);
  const auto& yellow = track.of(ConeColor::yellow);
  const auto min_cones = static_cast<std::size_t>(options.min_boundary_cones);
  for (int k = 0; k < 2; ++k) {
    const std::size_t have = (k == 0 ? blue : yellow).size();
    if (have >= min_cones) continue;
    out.add_message(TrackRule::missing_boundary,
                    std::string(k == 0 ? "left (blue)" : "right (yellow)") + " boundary has " +
                        std::to_string(have) + " cones, needs at least " +
                        std::to_string(min_cones),
                    static_cast<double>(have), static_cast<double>(min_cones),
                    to_p2(track.start));
  }
  if (!track.closed)
    out.add_message(TrackRule::closed_loop,
                    "track is not flagged closed (autocross/trackdrive need a closed loop)",
                    0.0, 1.0, to_p2(track.start));
  if (blue.size() < min_cones || yellow.size() < min_cones) return report;

  std::array<Boundary, 2> sides{make_boundary(blue, track.closed),
                                make_boundary(yellow, track.closed)};
  orient_boundaries(sides[0], sides[1]);
  const char* side_name[2] = {"left (blue)", "right (yellow)"};

  // Orange cones bridge boundary gaps (start line, lane entries).
  std::vector<P2> orange;
  for (ConeColor c : {ConeColor::orange_big, ConeColor::orange_small})
    for (const auto& cone : track.of(c)) orange.push_back({cone.position.x(), cone.position.y()});

  // closed_loop (closing segments) and cone_gap.
  double max_gap = 0.0;
  for (int k = 0; k < 2; ++k) {
    const Boundary& b = sides[k];
    for (std::size_t i = 0; i < b.segments(); ++i) {
      const P2 a = b.p[i], c = b.p[b.next(i)];
      double gap = dist(a, c);
      if (gap > options.max_cone_gap_m && !orange.empty()) {
        // Split at orange cones near the segment.
        std::vector<double> ts{0.0, 1.0};
        const P2 ac = c - a;
        const double l2 = dot(ac, ac);
        for (const P2& o : orange)
          if (point_segment_distance(o, a, c) <= options.orange_bridge_distance_m)
            ts.push_back(std::clamp(dot(o - a, ac) / l2, 0.0, 1.0));
        std::sort(ts.begin(), ts.end());
        gap = 0.0;
        for (std::size_t t = 1; t < ts.size(); ++t)
          gap = std::max(gap, (ts[t] - ts[t - 1]) * std::sqrt(l2));
      }
      max_gap = std::max(max_gap, gap);
      if (gap <= options.max_cone_gap_m) continue;
      const P2 mid = 0.5 * (a + c);
      if (b.closed && i + 1 == b.n()) {
        std::string what = std::string(side_name[k]) + " boundary does not close, closing gap";
        out.add(TrackRule::closed_loop, what.c_str(), gap, ">", options.max_cone_gap_m, mid);
      } else {
        std::string what = std::string(side_name[k]) + " cone gap";
        out.add(TrackRule::cone_gap, what.c_str(), gap, ">", options.max_cone_gap_m, mid);
      }
    }
  }
  report.max_cone_gap_m = max_gap;

  // self_intersection and boundaries_cross.
  for (int k = 0; k < 2; ++k) {
    const Boundary& b = sides[k];
    const std::size_t m = b.segments();
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = i + 2; j < m; ++j) {
        if (b.closed && i == 0 && j + 1 == m) continue;  // adjacent through the closure
        const P2 a0 = b.p[i], a1 = b.p[b.next(i)], c0 = b.p[j], c1 = b.p[b.next(j)];
        if (!segments_intersect(a0, a1, c0, c1)) continue;
        const P2 x = segment_intersection_point(a0, a1, c0, c1);
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "%s boundary crosses itself (segments %zu and %zu) at (%.2f, %.2f)",
                      side_name[k], i, j, x.x, x.y);
        out.add_message(TrackRule::self_intersection, buf, 1.0, 0.0, x);
      }
  }
  {
    const Boundary& l = sides[0];
    const Boundary& r = sides[1];
    for (std::size_t i = 0; i < l.segments(); ++i)
      for (std::size_t j = 0; j < r.segments(); ++j) {
        const P2 a0 = l.p[i], a1 = l.p[l.next(i)], c0 = r.p[j], c1 = r.p[r.next(j)];
        if (!segments_intersect(a0, a1, c0, c1)) continue;
        const P2 x = segment_intersection_point(a0, a1, c0, c1);
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "left segment %zu and right segment %zu cross at (%.2f, %.2f)", i, j, x.x,
                      x.y);
        out.add_message(TrackRule::boundaries_cross, buf, 1.0, 0.0, x);
      }
  }

  // lane_width.
  compute_segment_curvature(sides[0]);
  compute_segment_curvature(sides[1]);
  compute_width(sides[0], sides[1], options.lane_width_window_fraction);
  compute_width(sides[1], sides[0], options.lane_width_window_fraction);
  double min_width = std::numeric_limits<double>::infinity();
  const double width_limit = options.min_lane_width_m - options.lane_width_tolerance_m;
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
          out.add(TrackRule::lane_width, "lane width", b.width[worst], "<", width_limit,
                  b.p[worst]);
        });
    // Unreachable opposite side (window found nothing): treat as unmeasured.
    for (double& w : b.width)
      if (!std::isfinite(w)) w = options.min_lane_width_m;
  }
  if (std::isfinite(min_width)) report.min_lane_width_m = min_width;

  // Curvature-based rules: straights, hairpins, constant turns.
  const double kappa_straight = 1.0 / options.straight_min_radius_m;
  double longest = 0.0, min_outside = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    Boundary& b = sides[k];
    const std::size_t n = b.n();
    // Straights: runs of cones straight on the long-window curvature (cone
    // placement noise averages out), each end then extended over the cones that
    // are still straight on the short-window curvature (the long window blurs
    // the start of the turns).
    compute_curvature(b, options.curvature_window_m);
    std::vector<char> short_straight(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      short_straight[i] =
          (!b.closed && (i == 0 || i + 1 == n)) || std::abs(b.kappa[i]) < kappa_straight;
    compute_curvature(b, options.straight_curvature_window_m);
    std::vector<char> straight(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      straight[i] = (!b.closed && (i == 0 || i + 1 == n)) || std::abs(b.kappa[i]) < kappa_straight;
    for_each_run(
        n, b.closed, [&](std::size_t i) { return straight[i] != 0; },
        [&](std::size_t first, std::size_t len) {
          std::size_t last = (first + len - 1) % n;
          for (std::size_t added = len; added < n; ++added) {  // extend backwards
            if (!b.closed && first == 0) break;
            const std::size_t p = b.prev(first);
            if (straight[p] || !short_straight[p]) break;
            first = p;
          }
          for (std::size_t added = len; added < n; ++added) {  // extend forwards
            if (!b.closed && last + 1 == n) break;
            const std::size_t q = b.next(last);
            if (q == first || straight[q] || !short_straight[q]) break;
            last = q;
          }
          double l = b.length;
          if (!(len == n && b.closed)) {
            // The straight ends somewhere in the gaps to the turning cones: add half of each.
            l = b.arc(first, last);
            if (b.closed || first > 0) l += 0.5 * dist(b.p[b.prev(first)], b.p[first]);
            if (b.closed || last + 1 < n) l += 0.5 * dist(b.p[last], b.p[b.next(last)]);
          }
          longest = std::max(longest, l);
          if (l > options.max_straight_m) {
            std::string what = std::string(side_name[k]) + " straight length";
            out.add(TrackRule::straight_length, what.c_str(), l, ">", options.max_straight_m,
                    b.p[first]);
          }
        });
    // Turns on the short-window curvature.
    compute_curvature(b, options.curvature_window_m);
    auto turning = [&](std::size_t i) {
      if (!b.closed && (i == 0 || i + 1 == n)) return false;
      return std::abs(b.kappa[i]) >= kappa_straight;
    };
    // Hairpins: on the outer boundary of each turn (left boundary for right
    // turns, kappa < 0; right boundary for left turns), a run of turning cones
    // sweeping phi has outside diameter D = max chord / sin(min(phi, pi) / 2)
    // (exact for a circular arc; robust to cones off the ideal circle).
    const int outer_sign = k == 0 ? -1 : 1;
    for_each_run(
        n, b.closed,
        [&](std::size_t i) { return turning(i) && (b.kappa[i] > 0.0) == (outer_sign > 0); },
        [&](std::size_t first, std::size_t len) {
          double sweep = 0.0, chord = 0.0;
          for (std::size_t q = 0; q < len; ++q) {
            const std::size_t i = (first + q) % n;
            sweep += b.turn[i];
            for (std::size_t r = q + 1; r < len; ++r)
              chord = std::max(chord, dist(b.p[i], b.p[(first + r) % n]));
          }
          sweep = std::abs(sweep);
          if (len < 2 || sweep < 1e-6) return;
          const double d = chord / std::sin(0.5 * std::min(sweep, std::numbers::pi));
          min_outside = std::min(min_outside, d);
          if (d < options.min_hairpin_outside_diameter_m)
            out.add(TrackRule::hairpin_diameter, "turn outside diameter", d, "<",
                    options.min_hairpin_outside_diameter_m, b.p[(first + len / 2) % n]);
        });
    // Constant turns: lane-centre diameter at each turning cone, 2 (R + w/2)
    // on the inner boundary, 2 (R - w/2) on the outer one.
    std::vector<double> centre(n, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n; ++i) {
      if (!turning(i)) continue;
      const double r = 1.0 / std::abs(b.kappa[i]);
      const bool inner = (k == 0) == (b.kappa[i] > 0.0);
      centre[i] = inner ? 2.0 * r + b.width[i] : 2.0 * r - b.width[i];
    }
    for (int sign : {1, -1}) {
      for_each_run(
          n, b.closed,
          [&](std::size_t i) {
            return turning(i) && (b.kappa[i] > 0.0) == (sign > 0) &&
                   centre[i] > options.max_constant_turn_diameter_m;
          },
          [&](std::size_t first, std::size_t len) {
            double sweep = 0.0;
            std::vector<double> d;
            for (std::size_t q = 0; q < len; ++q) {
              const std::size_t i = (first + q) % n;
              sweep += b.turn[i];
              d.push_back(centre[i]);
            }
            // Median: the cones next to the straights read too wide.
            std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(len / 2), d.end());
            const double mean = d[len / 2];
            if (std::abs(sweep) < options.constant_turn_min_sweep_rad) return;
            out.add(TrackRule::constant_turn_diameter, "constant turn lane-centre diameter",
                    mean, ">", options.max_constant_turn_diameter_m,
                    b.p[(first + len / 2) % n]);
          });
    }
  }
  report.longest_straight_m = longest;
  if (std::isfinite(min_outside)) report.min_outside_diameter_m = min_outside;

  // lap_length.
  if (track.closed) {
    report.lap_length_m = 0.5 * (sides[0].length + sides[1].length);
    const double l = report.lap_length_m;
    if (l < options.min_lap_length_m)
      out.add(TrackRule::lap_length, "lap length", l, "<", options.min_lap_length_m,
              to_p2(track.start));
    else if (l > options.max_lap_length_m)
      out.add(TrackRule::lap_length, "lap length", l, ">", options.max_lap_length_m,
              to_p2(track.start));
  }
  return report;
}

/// Checks a slalom: cones in a straight line (within `slalom_line_tolerance_m`
/// of their least-squares line), consecutive spacing within
/// [min_slalom_spacing_m, max_slalom_spacing_m]. Needs at least 2 cones.
inline Expected<TrackRulesReport> check_slalom(const std::vector<Eigen::Vector2d>& cones,
                                               const TrackRulesOptions& options = {}) {
  using namespace detail;
  std::string why;
  if (!options.valid(&why))
    return Status(StatusCode::invalid_argument, "TrackRulesOptions: " + why);
  if (cones.size() < 2)
    return Status(StatusCode::invalid_argument, "check_slalom: needs at least 2 cones, got " +
                                                    std::to_string(cones.size()));
  TrackRulesReport report;
  ReportBuilder out(report, options.max_violations_per_rule);
  for (const auto& c : cones)
    if (!c.allFinite()) {
      out.add_message(TrackRule::invalid_value, "slalom cone coordinate is not finite",
                      std::numeric_limits<double>::quiet_NaN(), 0.0, {0.0, 0.0});
      return report;
    }
  for (std::size_t i = 1; i < cones.size(); ++i) {
    const double d = (cones[i] - cones[i - 1]).norm();
    const P2 mid{0.5 * (cones[i].x() + cones[i - 1].x()), 0.5 * (cones[i].y() + cones[i - 1].y())};
    if (d < options.min_slalom_spacing_m)
      out.add(TrackRule::slalom_spacing, "slalom cone spacing", d, "<",
              options.min_slalom_spacing_m, mid);
    else if (d > options.max_slalom_spacing_m)
      out.add(TrackRule::slalom_spacing, "slalom cone spacing", d, ">",
              options.max_slalom_spacing_m, mid);
  }
  // Total least squares line through the cones.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& c : cones) mean += c;
  mean /= static_cast<double>(cones.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& c : cones) cov += (c - mean) * (c - mean).transpose();
  const double a = cov(0, 0), b = cov(0, 1), d = cov(1, 1);
  const double theta = 0.5 * std::atan2(2.0 * b, a - d);  // principal direction
  const Eigen::Vector2d normal(-std::sin(theta), std::cos(theta));
  for (const auto& c : cones) {
    const double off = std::abs(normal.dot(c - mean));
    if (off > options.slalom_line_tolerance_m)
      out.add(TrackRule::slalom_spacing, "slalom cone off the line by", off, ">",
              options.slalom_line_tolerance_m, {c.x(), c.y()});
  }
  return report;
}

}  // namespace fsd::sim
