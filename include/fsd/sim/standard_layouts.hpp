// SPDX-License-Identifier: MIT
#pragma once
// Acceleration and Skidpad layouts from the geometry of the Formula Student rules and
// handbook, with their true driven centerline.
//
// Acceleration (x forward along the straight, y left, start line at x = 0):
//   blue cones at y = +w/2, yellow at y = -w/2, every `cone_spacing_m` between
//   the lines; two big orange cones on each side at +-`big_orange_offset_m`
//   around the start line (x = 0) and the finish line (x = 75 m); the exit
//   (braking) lane continues with small orange cones on both sides up to
//   x = 75 + exit_lane_length_m and is closed by one small orange cone on the
//   axis. Timekeeping lines at x = 0 (start) and x = 75 (finish). The car starts
//   `start_behind_line_m` (0.3 m) behind the start line, facing +x.
//   Centerline: from the start pose to the end of the exit lane.
//
// Skidpad (the crossing point at the origin, driving +x through it):
//   right circle centre (0, -d/2), left circle centre (0, +d/2), d = 18.25 m;
//   inner circles 15.25 m, outer 21.25 m diameter (cone centres), lane 3 m.
//   Driving the right circle clockwise its outer ring is on the car's left:
//   right circle inner = yellow, outer = blue; left circle (counter-clockwise)
//   inner = blue, outer = yellow. The outer rings are left open where they
//   would cross the other circle's lane (|y| < lane/2 + `outer_gap_margin_m`).
//   Entry and exit lanes 3 m wide along the x axis bounded by small orange
//   cones; the exit lane is closed by one small orange cone on the axis.
//   Timekeeping line across the crossing (x = 0) with four big orange cones
//   beside it at (+-1.3, +-(lane/2 + 0.5)).
//   Centerline = the driven sequence: entry -> right circle x2 -> left circle
//   x2 -> exit, as one polyline; the circles have radius d/2 so they pass
//   through the crossing (with the handbook numbers that is also the lane
//   centre, (inner + outer) / 4 = 9.125 m).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "fsd/core/cone.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/detail/rounded_path.hpp"
#include "fsd/sim/detail/track_geometry.hpp"

namespace fsd::sim {

struct AccelerationLayoutOptions {
  double length_m = 75.0;            ///< start line to finish line (handbook)
  double lane_width_m = 3.8;         ///< rules >= 3 m; 3.8 m as the PacSim/fssim layouts
  double cone_spacing_m = 5.0;       ///< rules: cones about every 5 m
  double exit_lane_length_m = 75.0;  ///< braking lane after the finish (PacSim layout: 75 m)
  double big_orange_offset_m = 0.3;  ///< big orange cones this far before/after each line
  double timekeeping_overhang_m = 1.0;  ///< lines extend this beyond each boundary
  double start_behind_line_m = 0.3;  ///< handbook: start 0.3 m behind the start line
  double centerline_spacing_m = 1.0;

  bool valid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(length_m)) return fail("length_m must be finite and > 0");
    if (!pos(lane_width_m)) return fail("lane_width_m must be finite and > 0");
    if (!pos(cone_spacing_m) || cone_spacing_m > length_m)
      return fail("cone_spacing_m must be finite, > 0 and <= length_m");
    if (!pos(exit_lane_length_m)) return fail("exit_lane_length_m must be finite and > 0");
    if (!pos(big_orange_offset_m) || 2.0 * big_orange_offset_m >= cone_spacing_m)
      return fail("big_orange_offset_m must be > 0 and below half the cone spacing");
    if (!(std::isfinite(timekeeping_overhang_m) && timekeeping_overhang_m >= 0.0))
      return fail("timekeeping_overhang_m must be finite and >= 0");
    if (!(std::isfinite(start_behind_line_m) && start_behind_line_m >= 0.0))
      return fail("start_behind_line_m must be finite and >= 0");
    if (!pos(centerline_spacing_m)) return fail("centerline_spacing_m must be finite and > 0");
    return true;
  }
};

struct SkidpadLayoutOptions {
  double centre_distance_m = 18.25;  ///< handbook: circle centres 18.25 m apart
  double inner_diameter_m = 15.25;   ///< handbook: inner circles 15.25 m (cone centres)
  double outer_diameter_m = 21.25;   ///< handbook: outer circles 21.25 m (cone centres)
  double lane_width_m = 3.0;         ///< entry/exit lanes (handbook: 3 m)
  double circle_cone_spacing_m = 3.0;  ///< max spacing along the circles
  double lane_cone_spacing_m = 4.0;    ///< max spacing along entry/exit lanes
  double entry_length_m = 20.0;      ///< entry lane starts this far before the crossing
  double exit_length_m = 20.0;       ///< exit lane ends this far after the crossing
  double start_distance_m = 15.0;    ///< start pose this far before the crossing
  double outer_gap_margin_m = 0.15;  ///< outer rings open for |y| < lane/2 + this
  double timekeeping_overhang_m = 1.5;  ///< line spans |y| <= lane/2 + this (PacSim: 3 m)
  int laps_per_circle = 2;           ///< handbook: two laps of each circle
  double centerline_spacing_m = 1.0;

  bool valid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(centre_distance_m) || !pos(inner_diameter_m) || !pos(outer_diameter_m))
      return fail("centre distance and circle diameters must be finite and > 0");
    if (!(inner_diameter_m < outer_diameter_m))
      return fail("inner_diameter_m must be below outer_diameter_m");
    if (!(outer_diameter_m < 2.0 * centre_distance_m))
      return fail("outer circles must not overlap past each other's centre");
    if (!pos(lane_width_m) || lane_width_m >= centre_distance_m)
      return fail("lane_width_m must be finite, > 0 and below centre_distance_m");
    // The inner rings must leave the crossing lane open.
    if (!(0.5 * centre_distance_m - 0.5 * inner_diameter_m >= 0.5 * lane_width_m - 1e-9))
      return fail("inner circles leave no lane of lane_width_m at the crossing");
    if (!pos(circle_cone_spacing_m) || !pos(lane_cone_spacing_m))
      return fail("cone spacings must be finite and > 0");
    if (!pos(entry_length_m) || !pos(exit_length_m))
      return fail("entry_length_m and exit_length_m must be finite and > 0");
    if (!pos(start_distance_m) || start_distance_m > entry_length_m)
      return fail("start_distance_m must be in (0, entry_length_m]");
    if (!(std::isfinite(outer_gap_margin_m) && outer_gap_margin_m >= 0.0))
      return fail("outer_gap_margin_m must be finite and >= 0");
    if (!(std::isfinite(timekeeping_overhang_m) && timekeeping_overhang_m >= 0.0))
      return fail("timekeeping_overhang_m must be finite and >= 0");
    if (laps_per_circle < 1 || laps_per_circle > 10)
      return fail("laps_per_circle must be in [1, 10]");
    if (!pos(centerline_spacing_m)) return fail("centerline_spacing_m must be finite and > 0");
    return true;
  }
};

/// The acceleration layout (open track, two timekeeping lines: start, finish).
inline Expected<Track> acceleration_layout(const AccelerationLayoutOptions& o = {}) {
  using namespace detail;
  std::string why;
  if (!o.valid(&why))
    return Status(StatusCode::invalid_argument, "AccelerationLayoutOptions: " + why);
  Track t;
  t.name = "acceleration";
  t.closed = false;
  const double h = 0.5 * o.lane_width_m;
  const auto n = static_cast<int>(std::ceil(o.length_m / o.cone_spacing_m - 1e-9));
  const double step = o.length_m / n;
  for (int k = 1; k < n; ++k) {  // the lines themselves carry big orange cones
    t.add(make_cone({k * step, h}, ConeColor::blue));
    t.add(make_cone({k * step, -h}, ConeColor::yellow));
  }
  for (double x : {-o.big_orange_offset_m, o.big_orange_offset_m, o.length_m - o.big_orange_offset_m,
                   o.length_m + o.big_orange_offset_m})
    for (double y : {h, -h}) t.add(make_cone({x, y}, ConeColor::orange_big));
  const double end = o.length_m + o.exit_lane_length_m;
  const auto ne = static_cast<int>(std::ceil(o.exit_lane_length_m / o.cone_spacing_m - 1e-9));
  for (int k = 1; k <= ne; ++k) {
    const double x = o.length_m + o.exit_lane_length_m * k / ne;
    for (double y : {h, -h}) t.add(make_cone({x, y}, ConeColor::orange_small));
  }
  t.add(make_cone({end, 0.0}, ConeColor::orange_small));
  const double ty = h + o.timekeeping_overhang_m;
  t.timekeeping.push_back({Eigen::Vector2d(0.0, -ty), Eigen::Vector2d(0.0, ty)});
  t.timekeeping.push_back(
      {Eigen::Vector2d(o.length_m, -ty), Eigen::Vector2d(o.length_m, ty)});
  t.start = Pose2d{-o.start_behind_line_m, 0.0, 0.0};
  RoundedPath path;
  PathPiece s;
  s.start = {-o.start_behind_line_m, 0.0};
  s.length_m = end + o.start_behind_line_m;
  path.pieces.push_back(s);
  t.centerline = sample_centerline(path, o.centerline_spacing_m, h, h, false);
  return t;
}

/// The skidpad layout (open track: entry, figure of eight, exit).
inline Expected<Track> skidpad_layout(const SkidpadLayoutOptions& o = {}) {
  using namespace detail;
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "SkidpadLayoutOptions: " + why);
  constexpr double kPi = std::numbers::pi;
  Track t;
  t.name = "skidpad";
  t.closed = false;
  const double c = 0.5 * o.centre_distance_m;
  const double ri = 0.5 * o.inner_diameter_m, ro = 0.5 * o.outer_diameter_m;
  const double h = 0.5 * o.lane_width_m;
  // Inner rings: full circles, a cone at the point nearest the crossing.
  const auto ni = static_cast<int>(std::ceil(2.0 * kPi * ri / o.circle_cone_spacing_m - 1e-9));
  for (int side : {1, -1}) {  // +1 = left circle (centre +y), -1 = right circle
    const double cy = side * c;
    const ConeColor inner = side > 0 ? ConeColor::blue : ConeColor::yellow;
    const ConeColor outer = side > 0 ? ConeColor::yellow : ConeColor::blue;
    const double a0 = side > 0 ? -0.5 * kPi : 0.5 * kPi;  // towards the crossing
    for (int k = 0; k < ni; ++k) {
      const double a = a0 + 2.0 * kPi * k / ni;
      t.add(make_cone({ri * std::cos(a), cy + ri * std::sin(a)}, inner));
    }
    // Outer ring: open where |y| < h + margin (the other circle's lane).
    const double ylim = h + o.outer_gap_margin_m;
    const double q = (c - ylim) / ro;  // cos of the half-opening angle
    const double half_open = q < 1.0 ? std::acos(std::clamp(q, -1.0, 1.0)) : 0.0;
    const double span = 2.0 * kPi - 2.0 * half_open;
    const auto no = static_cast<int>(std::ceil(span * ro / o.circle_cone_spacing_m - 1e-9));
    for (int k = 0; k <= no; ++k) {
      if (half_open == 0.0 && k == no) break;  // full circle: last = first
      const double a = a0 + half_open + span * k / no;
      t.add(make_cone({ro * std::cos(a), cy + ro * std::sin(a)}, outer));
    }
  }
  // Entry and exit lanes: small orange from the lane ends to where the outer rings start.
  const double ylim = h + o.outer_gap_margin_m;
  const double xring = std::sqrt(std::max(0.0, ro * ro - (c - ylim) * (c - ylim)));
  auto lane = [&](double x0, double x1) {  // x0 -> x1 inclusive
    const double len = std::abs(x1 - x0);
    const auto n = static_cast<int>(std::max(1.0, std::ceil(len / o.lane_cone_spacing_m - 1e-9)));
    for (int k = 0; k <= n; ++k) {
      const double x = x0 + (x1 - x0) * k / n;
      for (double y : {h, -h}) t.add(make_cone({x, y}, ConeColor::orange_small));
    }
  };
  const double gap = o.lane_cone_spacing_m;  // first lane cone this far from the ring's end
  if (o.entry_length_m > xring + gap) lane(-o.entry_length_m, -(xring + gap));
  if (o.exit_length_m > xring + gap) lane(xring + gap, o.exit_length_m);
  t.add(make_cone({o.exit_length_m, 0.0}, ConeColor::orange_small));
  for (double x : {-1.3, 1.3})
    for (double y : {h + 0.5, -(h + 0.5)}) t.add(make_cone({x, y}, ConeColor::orange_big));
  const double ty = h + o.timekeeping_overhang_m;
  t.timekeeping.push_back({Eigen::Vector2d(0.0, -ty), Eigen::Vector2d(0.0, ty)});
  t.start = Pose2d{-o.start_distance_m, 0.0, 0.0};
  // Driven centerline: circles of radius d/2 through the crossing (with the
  // handbook numbers this is also the lane centre, (ri + ro) / 2 = 9.125 m).
  const double rc = c;
  RoundedPath path;
  PathPiece entry;
  entry.start = {-o.start_distance_m, 0.0};
  entry.length_m = o.start_distance_m;
  path.pieces.push_back(entry);
  PathPiece right;
  right.start = {0.0, 0.0};
  right.length_m = o.laps_per_circle * 2.0 * kPi * rc;
  right.kappa = -1.0 / rc;
  path.pieces.push_back(right);
  PathPiece left = right;
  left.kappa = 1.0 / rc;
  path.pieces.push_back(left);
  PathPiece exit;
  exit.start = {0.0, 0.0};
  exit.length_m = o.exit_length_m;
  path.pieces.push_back(exit);
  t.centerline = sample_centerline(path, o.centerline_spacing_m, h, h, false);
  return t;
}

}  // namespace fsd::sim
