// SPDX-License-Identifier: MIT
#pragma once
// Random closed autocross/trackdrive layouts from a seed, obeying the FS track
// rules (checked with check_track_rules before they are returned).
//
// Construction (docs/sim-tracks.md):
//  1. A random star-shaped polygon: n vertices at jittered angles around the
//     origin with random radii (concave vertices give S-bends). Vertices that
//     turn less than `min_vertex_turn_rad` are dropped.
//  2. Every vertex becomes a circular arc of random lane-centre radius in
//     [min_turn_radius_m, max_turn_radius_m] tangent to both edges (a rounded
//     polygon: straights and constant-radius turns, like real layouts). The
//     polygon is scaled so the centerline has a random lap length in
//     [min_lap_length_m, max_lap_length_m]; straights must stay within
//     [0, max_straight_m].
//  3. Separate parts of the track must keep `section_clearance_m` between
//     their boundaries (centerline samples further apart along the lap than
//     two lane separations must be at least lane + clearance apart).
//  4. Cones on both boundaries at +-lane/2: blue on the left, yellow on the
//     right in the driving direction, which is counter-clockwise (or clockwise
//     with `clockwise`). Piece ends get a cone; spacing <= straight/turn spacing.
//  5. The timekeeping (start/finish) line crosses the middle of the longest
//     straight, with two big orange cones on each boundary at +-0.65 m from it
//     (blue/yellow cones closer than 1 m to them are dropped). The start pose is
//     on the centerline `start_behind_line_m` before the line, facing along it.
//     The centerline (x, y, width_left, width_right) starts at the line.
//  6. check_track_rules(track, rules); a failing candidate is discarded and the
//     next one is drawn from the same random stream (deterministic per seed).
// No I/O; the random numbers are SplitMix64 (identical on every platform).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/detail/rounded_path.hpp"
#include "fsd/sim/detail/track_geometry.hpp"
#include "fsd/sim/track_rules.hpp"

namespace fsd::sim {

struct TrackGeneratorOptions {
  double min_lap_length_m = 220.0;   ///< centerline lap length drawn in [min, max]
  double max_lap_length_m = 450.0;   ///< (rules: 200-500 m)
  double min_lane_width_m = 3.0;     ///< lane width per track drawn in [min, max] (rules >= 3 m)
  double max_lane_width_m = 4.0;
  int min_vertices = 6;              ///< polygon corners (= turns) drawn in [min, max]
  int max_vertices = 11;
  double min_turn_radius_m = 4.5;    ///< lane-centre turn radius (outside diameter >= 9 m + lane)
  double max_turn_radius_m = 20.0;   ///< (constant turns <= 50 m diameter)
  double min_vertex_turn_rad = 0.35;  ///< shallower corners are removed (~20 deg)
  double max_straight_m = 70.0;      ///< generated straights (rules <= 80 m; margin for the checker)
  double min_start_straight_m = 12.0;  ///< the timekeeping straight is at least this long
  double section_clearance_m = 3.0;  ///< between boundaries of different parts of the track
  double straight_cone_spacing_m = 5.0;  ///< cone spacing along straights (rules: about 5 m)
  double turn_cone_spacing_m = 3.0;      ///< cone spacing along turns
  double min_cone_spacing_m = 1.0;       ///< closer cones on a boundary are merged
  double big_orange_offset_m = 0.65;     ///< big orange cones at +-this along the lane from the line
  bool big_orange_cones = true;          ///< false: the line is given by its timing points only
  double timekeeping_overhang_m = 1.0;   ///< timekeeping line extends beyond each boundary
  double start_behind_line_m = 0.3;      ///< start pose this far before the timekeeping line
  double centerline_spacing_m = 1.0;     ///< sample spacing of the true centerline
  bool clockwise = false;                ///< driving direction (default counter-clockwise)
  int max_attempts = 200;                ///< candidates tried before giving up
  TrackRulesOptions rules{};             ///< what every returned track satisfies

  bool valid(std::string* why) const {
    auto fail = [&](const std::string& msg) {
      if (why) *why = msg;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(min_lap_length_m) || !pos(max_lap_length_m) || min_lap_length_m > max_lap_length_m)
      return fail("lap length needs 0 < min_lap_length_m <= max_lap_length_m");
    if (!pos(min_lane_width_m) || !pos(max_lane_width_m) || min_lane_width_m > max_lane_width_m)
      return fail("lane width needs 0 < min_lane_width_m <= max_lane_width_m");
    if (min_vertices < 3 || max_vertices < min_vertices || max_vertices > 64)
      return fail("vertices need 3 <= min_vertices <= max_vertices <= 64");
    if (!pos(min_turn_radius_m) || !pos(max_turn_radius_m) ||
        min_turn_radius_m > max_turn_radius_m)
      return fail("turn radius needs 0 < min_turn_radius_m <= max_turn_radius_m");
    if (!(min_turn_radius_m > 0.5 * max_lane_width_m))
      return fail("min_turn_radius_m must exceed half the lane width (inner boundary radius > 0)");
    if (!(std::isfinite(min_vertex_turn_rad) && min_vertex_turn_rad >= 0.0 &&
          min_vertex_turn_rad < 1.0))
      return fail("min_vertex_turn_rad must be in [0, 1)");
    if (!pos(max_straight_m)) return fail("max_straight_m must be finite and > 0");
    if (!(std::isfinite(min_start_straight_m) && min_start_straight_m >= 0.0 &&
          min_start_straight_m <= max_straight_m))
      return fail("min_start_straight_m must be in [0, max_straight_m]");
    if (!(std::isfinite(section_clearance_m) && section_clearance_m >= 0.0))
      return fail("section_clearance_m must be finite and >= 0");
    if (!pos(straight_cone_spacing_m) || !pos(turn_cone_spacing_m))
      return fail("cone spacings must be finite and > 0");
    if (!(std::isfinite(min_cone_spacing_m) && min_cone_spacing_m >= 0.0 &&
          min_cone_spacing_m < std::min(straight_cone_spacing_m, turn_cone_spacing_m)))
      return fail("min_cone_spacing_m must be >= 0 and below both cone spacings");
    if (!(std::isfinite(big_orange_offset_m) && big_orange_offset_m > 0.0 &&
          2.0 * big_orange_offset_m < min_start_straight_m))
      return fail("big_orange_offset_m must be > 0 and fit on the start straight");
    if (!(std::isfinite(timekeeping_overhang_m) && timekeeping_overhang_m >= 0.0))
      return fail("timekeeping_overhang_m must be finite and >= 0");
    if (!(std::isfinite(start_behind_line_m) && start_behind_line_m >= 0.0 &&
          start_behind_line_m <= 0.5 * min_start_straight_m))
      return fail("start_behind_line_m must be in [0, min_start_straight_m / 2]");
    if (!pos(centerline_spacing_m)) return fail("centerline_spacing_m must be finite and > 0");
    if (max_attempts < 1) return fail("max_attempts must be >= 1");
    std::string rwhy;
    if (!rules.valid(&rwhy)) return fail("rules: " + rwhy);
    if (min_lap_length_m < rules.min_lap_length_m || max_lap_length_m > rules.max_lap_length_m)
      return fail("lap length range must lie inside the rules' lap length range");
    return true;
  }
};

/// Why candidates were discarded (for tests and diagnostics).
struct TrackGeneratorStats {
  int attempts = 0;           ///< candidates drawn, including the accepted one
  int rejected_geometry = 0;  ///< corners did not fit, straights too long/short
  int rejected_clearance = 0; ///< two parts of the track too close
  int rejected_rules = 0;     ///< the rules checker found a violation
  std::string last_rejection;
};

namespace detail {

/// True when centerline samples far apart along the lap come closer than `sep`.
inline bool sections_too_close(const std::vector<P2>& pts, double ds, double sep) {
  const std::size_t n = pts.size();
  const auto window = static_cast<std::size_t>(std::ceil(2.0 * sep / ds));
  if (2 * window >= n) return false;
  const double sep2 = sep * sep;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + window; j < n && j + window < n + i; ++j) {
      const double dx = pts[i].x - pts[j].x, dy = pts[i].y - pts[j].y;
      if (dx * dx + dy * dy < sep2) return true;
    }
  return false;
}

/// A drawn layout before it is laid out: the polygon of its corners (unscaled), the lane
/// centre radius of each corner, the lane width and the target lap length.
struct LayoutCandidate {
  std::vector<P2> polygon;
  std::vector<double> radius_m;
  double width_m = 0.0;
  double lap_length_m = 0.0;
  bool scale_to_length = true;  ///< false: the polygon is already in metres
};

/// Step 1: a random star-shaped polygon (n vertices at jittered angles around the origin
/// with random radii; shallow corners removed), its width, lap length and corner radii.
inline LayoutCandidate draw_star_layout(SplitMix64& rng, const TrackGeneratorOptions& o) {
  constexpr double kPi = std::numbers::pi;
  LayoutCandidate c;
  const int n = rng.uniform_int(o.min_vertices, o.max_vertices);
  std::vector<P2>& v = c.polygon;
  for (int k = 0; k < n; ++k) {
    const double step = 2.0 * kPi / n;
    const double ang = step * (k + rng.uniform(-0.3, 0.3));
    const double rad = rng.uniform(0.35, 1.0);
    v.push_back({rad * std::cos(ang), rad * std::sin(ang)});
  }
  if (o.clockwise) std::reverse(v.begin(), v.end());
  // Drop shallow corners (repeat: dropping one changes its neighbours).
  for (bool changed = true; changed && v.size() >= 3;) {
    changed = false;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const P2 a = v[(i + v.size() - 1) % v.size()], b = v[i], cc = v[(i + 1) % v.size()];
      const double turn = std::atan2(cross(b - a, cc - b), dot(b - a, cc - b));
      if (std::abs(turn) < o.min_vertex_turn_rad) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  c.width_m = rng.uniform(o.min_lane_width_m, o.max_lane_width_m);
  c.lap_length_m = rng.uniform(o.min_lap_length_m, o.max_lap_length_m);
  for (std::size_t i = 0; i < v.size(); ++i) c.radius_m.push_back(rng.uniform(o.min_turn_radius_m, o.max_turn_radius_m));
  return c;
}

/// Step 2: the rounded polygon at its lap length (straights and constant-radius turns),
/// starting in the middle of its longest straight; nullopt (and the reason in `st`) when
/// the corners do not fit or a straight is too long or the start straight too short.
inline std::optional<RoundedPath> lay_out(LayoutCandidate& c, const TrackGeneratorOptions& o, TrackGeneratorStats& st) {
  auto reject = [&](const char* why) -> std::optional<RoundedPath> {
    ++st.rejected_geometry;
    st.last_rejection = why;
    return std::nullopt;
  };
  std::vector<P2>& v = c.polygon;
  if (v.size() < 3) return reject("fewer than 3 corners");
  if (c.scale_to_length) {
    // L(s) = s * perimeter - sum(2 t_i - r_i |phi_i|), radii fixed.
    double perimeter = 0.0, correction = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const P2 a = v[(i + v.size() - 1) % v.size()], b = v[i], cc = v[(i + 1) % v.size()];
      perimeter += dist(b, cc);
      const double phi = std::abs(std::atan2(cross(b - a, cc - b), dot(b - a, cc - b)));
      correction += 2.0 * c.radius_m[i] * std::tan(0.5 * phi) - c.radius_m[i] * phi;
    }
    const double scale = (c.lap_length_m + correction) / perimeter;
    if (!(scale > 0.0)) return reject("no positive scale reaches the lap length");
    for (auto& p : v) p = scale * p;
  }
  auto rounded = make_rounded_polygon(v, c.radius_m);
  if (!rounded) return reject("corner arcs do not fit on the edges");
  std::size_t longest = 0;
  bool straights_ok = true;
  for (std::size_t i = 0; i < rounded->pieces.size(); i += 2) {
    if (rounded->pieces[i].length_m > o.max_straight_m) straights_ok = false;
    if (rounded->pieces[i].length_m > rounded->pieces[longest].length_m) longest = i;
  }
  if (!straights_ok) return reject("straight too long");
  if (rounded->pieces[longest].length_m < o.min_start_straight_m) return reject("start straight too short");
  RoundedPath path;
  const PathPiece& ls = rounded->pieces[longest];
  PathPiece second = ls, first = ls;
  second.start = ls.point_at(0.5 * ls.length_m);
  second.length_m = 0.5 * ls.length_m;
  first.length_m = 0.5 * ls.length_m;
  path.pieces.push_back(second);
  for (std::size_t k = 1; k < rounded->pieces.size(); ++k)
    path.pieces.push_back(rounded->pieces[(longest + k) % rounded->pieces.size()]);
  path.pieces.push_back(first);
  return path;
}

/// Step 3: separate parts of the track keep `section_clearance_m` between their boundaries.
inline bool clear_of_itself(const RoundedPath& path, double width_m, const TrackGeneratorOptions& o,
                            TrackGeneratorStats& st) {
  const double total = path.length();
  const double ds = 1.0;
  std::vector<P2> samples;
  for (double s = 0.0; s < total; s += ds) samples.push_back(path.point_at(s));
  if (!sections_too_close(samples, ds, width_m + o.section_clearance_m)) return true;
  ++st.rejected_clearance;
  st.last_rejection = "two parts of the track are too close";
  return false;
}

/// Steps 4 and 5: cones on both boundaries, big orange cones and the timekeeping line at
/// the start of the path, the start pose behind it and the true centerline.
inline Track place_track(const RoundedPath& path, double width_m, const TrackGeneratorOptions& o, std::uint64_t seed) {
  Track track;
  track.name = "generated-" + std::to_string(seed);
  track.closed = true;
  const double half = 0.5 * width_m;
  std::vector<P2> big;
  if (o.big_orange_cones)
    for (double lat : {half, -half})
      for (double off : {-o.big_orange_offset_m, o.big_orange_offset_m}) big.push_back(path.point_at(off, lat));
  for (double lat : {half, -half}) {
    const auto cones = place_cones(path, lat, o.straight_cone_spacing_m, o.turn_cone_spacing_m, o.min_cone_spacing_m, true);
    for (const P2& p : cones) {
      bool near_big = false;
      for (const P2& b : big) near_big = near_big || dist(p, b) < 1.0;
      if (!near_big) track.add(make_cone(p, lat > 0 ? ConeColor::blue : ConeColor::yellow));
    }
  }
  for (const P2& b : big) track.add(make_cone(b, ConeColor::orange_big));
  double h0 = 0.0;
  const P2 left_end = path.point_at(0.0, half + o.timekeeping_overhang_m, &h0);
  const P2 right_end = path.point_at(0.0, -half - o.timekeeping_overhang_m);
  track.timekeeping.push_back({Eigen::Vector2d(right_end.x, right_end.y), Eigen::Vector2d(left_end.x, left_end.y)});
  double hs = 0.0;
  const P2 sp = path.point_at(-o.start_behind_line_m, 0.0, &hs);
  track.start = Pose2d{sp.x, sp.y, wrap_angle(hs)};
  track.centerline = sample_centerline(path, o.centerline_spacing_m, half, half, true);
  return track;
}

/// The generator loop over any layout drawer: draw, lay out, check clearance, place the
/// cones, check the rules; a failing candidate is discarded and the next one drawn from
/// the same random stream (deterministic per seed).
template <typename Draw>
Expected<Track> generate_layout(std::uint64_t seed, const TrackGeneratorOptions& options, TrackGeneratorStats* stats,
                                Draw&& draw) {
  std::string why;
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "TrackGeneratorOptions: " + why);
  TrackGeneratorStats local;
  TrackGeneratorStats& st = stats ? *stats : local;
  st = {};
  SplitMix64 rng(seed ^ 0x5DEECE66DA3B9F1Full);
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    ++st.attempts;
    LayoutCandidate c = draw(rng, options);
    auto path = lay_out(c, options, st);
    if (!path || !clear_of_itself(*path, c.width_m, options, st)) continue;
    Track track = place_track(*path, c.width_m, options, seed);
    auto report = check_track_rules(track, options.rules);
    if (!report) return report.error();
    if (!report->ok()) {
      ++st.rejected_rules;
      st.last_rejection = report->violations.front().message;
      continue;
    }
    return track;
  }
  return Status(StatusCode::not_found, "generate_track: no candidate met the track rules in " +
                                           std::to_string(options.max_attempts) + " attempts (last: " +
                                           st.last_rejection + ")");
}

}  // namespace detail

/// A random closed track that passes check_track_rules(track, options.rules),
/// deterministic in `seed`. Errors: invalid_argument for invalid options,
/// not_found when no candidate passed within options.max_attempts.
inline Expected<Track> generate_track(std::uint64_t seed, const TrackGeneratorOptions& options = {},
                                      TrackGeneratorStats* stats = nullptr) {
  return detail::generate_layout(seed, options, stats, detail::draw_star_layout);
}

}  // namespace fsd::sim
