// SPDX-License-Identifier: MIT
#pragma once
// The "paperclip": two parallel straights joined by two hairpins of the same radius — the
// layout where the racing MPC must brake from its top speed on a long straight into the
// tightest turn the rules allow. Exact geometry (straights and circular arcs, cones on the
// boundaries at +- lane/2), for tests of the racing line and of the MPC's progress in
// hairpins. A hairpin is given by its outside diameter, as the rules state it (>= 9 m); the
// inner boundary is then at outside radius - lane width. The lap is shorter than the rules'
// 200 m for straights below ~85 m: the layout is a stress test, not a competition track.
//
// Driving is counter-clockwise (both hairpins turn left) unless `clockwise`. The start
// pose is on the centerline of the first straight, `start_behind_line_m` before its
// middle, where the timekeeping line crosses with two big orange cones on each boundary.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "fsd/core/angle.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/detail/rounded_path.hpp"

namespace fsd::sim {

struct PaperclipOptions {
  double straight_m = 80.0;                    ///< length of each straight (rules: <= 80 m)
  double hairpin_outside_diameter_m = 9.0;     ///< outside diameter of both hairpins (rules: >= 9 m)
  double lane_width_m = 3.0;                   ///< between the cone centres (rules: >= 3 m)
  double min_inner_radius_m = 1.0;             ///< the inner boundary of a hairpin keeps at least this radius
  double straight_cone_spacing_m = 5.0;        ///< cone spacing on the straights (rules: about 5 m)
  double turn_cone_spacing_m = 1.5;            ///< cone spacing along each boundary in the hairpins
  double big_orange_offset_m = 0.65;           ///< big orange cones at +- this along the lane from the line
  double start_behind_line_m = 0.3;            ///< start pose this far before the timekeeping line
  double centerline_spacing_m = 0.5;           ///< sample spacing of the true centerline
  bool clockwise = false;                      ///< driving direction
  bool valid(std::string* why = nullptr) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(straight_m) || straight_m < 4.0 * big_orange_offset_m) return fail("paperclip: straight_m must be > 4 x big_orange_offset_m");
    if (!pos(lane_width_m)) return fail("paperclip: lane_width_m must be > 0");
    if (!pos(min_inner_radius_m)) return fail("paperclip: min_inner_radius_m must be > 0");
    if (!(std::isfinite(hairpin_outside_diameter_m) && 0.5 * hairpin_outside_diameter_m >= lane_width_m + min_inner_radius_m))
      return fail("paperclip: the hairpin's outside radius must exceed lane_width_m + min_inner_radius_m");
    if (!pos(straight_cone_spacing_m) || !pos(turn_cone_spacing_m)) return fail("paperclip: cone spacings must be > 0");
    if (!pos(big_orange_offset_m)) return fail("paperclip: big_orange_offset_m must be > 0");
    if (!(std::isfinite(start_behind_line_m) && start_behind_line_m >= 0.0 && start_behind_line_m < 0.25 * straight_m))
      return fail("paperclip: start_behind_line_m must be in [0, straight_m / 4)");
    if (!pos(centerline_spacing_m)) return fail("paperclip: centerline_spacing_m must be > 0");
    return true;
  }
};

/// The paperclip for `o`; invalid_argument names the bad option.
inline Expected<Track> paperclip_layout(const PaperclipOptions& o = {}) {
  using namespace detail;
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, why);
  const double half = 0.5 * o.lane_width_m;
  const double rc = 0.5 * o.hairpin_outside_diameter_m - half;  // lane-centre radius
  const double turn = o.clockwise ? -1.0 : 1.0;
  const double pi = std::numbers::pi;
  // The first straight is split at its middle (the timekeeping line): the path starts there.
  RoundedPath path;
  const P2 start{0.0, 0.0};
  PathPiece s1{start, 0.0, 0.5 * o.straight_m, 0.0};
  PathPiece a1{s1.end_point(), 0.0, pi * rc, turn / rc};
  PathPiece s2{a1.end_point(), a1.heading_at(a1.length_m), o.straight_m, 0.0};
  PathPiece a2{s2.end_point(), s2.heading_rad, pi * rc, turn / rc};
  PathPiece s3{a2.end_point(), a2.heading_at(a2.length_m), 0.5 * o.straight_m, 0.0};
  path.pieces = {s1, a1, s2, a2, s3};
  Track track;
  track.name = "paperclip-" + std::to_string(static_cast<int>(std::lround(o.straight_m))) + "m-" +
               std::to_string(o.hairpin_outside_diameter_m).substr(0, 4) + "d-" +
               std::to_string(o.lane_width_m).substr(0, 3) + "w";
  track.closed = true;
  std::vector<P2> big;
  for (double lat : {half, -half})
    for (double off : {-o.big_orange_offset_m, o.big_orange_offset_m}) big.push_back(path.point_at(off, lat));
  for (double lat : {half, -half}) {
    const auto cones = place_cones(path, lat, o.straight_cone_spacing_m, o.turn_cone_spacing_m, 0.5, true);
    for (const P2& p : cones) {
      bool near_big = false;
      for (const P2& b : big) near_big = near_big || dist(p, b) < 1.0;
      if (!near_big) track.add(make_cone(p, lat > 0.0 ? ConeColor::blue : ConeColor::yellow));
    }
  }
  for (const P2& b : big) track.add(make_cone(b, ConeColor::orange_big));
  const P2 l = path.point_at(0.0, half + 1.0), r = path.point_at(0.0, -half - 1.0);
  track.timekeeping.push_back({Eigen::Vector2d(r.x, r.y), Eigen::Vector2d(l.x, l.y)});
  double h = 0.0;
  const P2 sp = path.point_at(-o.start_behind_line_m, 0.0, &h);
  track.start = Pose2d{sp.x, sp.y, wrap_angle(h)};
  track.centerline = sample_centerline(path, o.centerline_spacing_m, half, half, true);
  return track;
}

}  // namespace fsd::sim
