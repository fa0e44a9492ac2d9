// SPDX-License-Identifier: MIT
#pragma once
// Geometry plausibility: the limits every track must meet before anything is
// computed from it, so that no file that parses can make a later step crash or
// allocate without bound (a coordinate typed as 1682000000 would make a 0.5 m
// resampling of its boundary 6.7e9 points long).
//
// Rules (ids as printed at the start of every message):
//  * finite        every coordinate is a finite number;
//  * extent        every coordinate lies within +-max_abs_coordinate_m of the
//                  origin (track files use a local frame: a venue is < 1 km);
//  * cone_count    at most max_cones cones;
//  * distinct_points a boundary the simulator follows has >= 2 points further
//                  apart than duplicate_distance_m;
//  * segment_length consecutive points of an ordered boundary or of a
//                  centerline are at most max_segment_m apart;
//  * path_length   a boundary or centerline is at most max_path_length_m long;
//  * sample_count  a polyline resampled every `spacing` has at most
//                  max_samples points.
// The readers apply finite, extent and cone_count with the file and line; the
// simulator's scenario set-up applies all of them to the parsed track.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"

namespace fsd {

enum class GeometryRule : unsigned char {
  finite,
  extent,
  cone_count,
  distinct_points,
  segment_length,
  path_length,
  sample_count,
};

constexpr std::string_view to_string(GeometryRule r) noexcept {
  switch (r) {
    case GeometryRule::finite: return "finite";
    case GeometryRule::extent: return "extent";
    case GeometryRule::cone_count: return "cone_count";
    case GeometryRule::distinct_points: return "distinct_points";
    case GeometryRule::segment_length: return "segment_length";
    case GeometryRule::path_length: return "path_length";
    case GeometryRule::sample_count: return "sample_count";
  }
  return "invalid";
}

struct GeometryLimits {
  double max_abs_coordinate_m = 10'000.0;  ///< |x|, |y| at most this (local track frame)
  std::size_t max_cones = 1'000'000;      ///< cones in one track
  /// Same-class cones closer than this are one cone listed twice (a small cone's
  /// base is 0.228 m wide, so two real cones cannot stand this close).
  double duplicate_distance_m = 0.1;
  /// Consecutive cones of an ordered boundary, or centerline points, at most
  /// this far apart (rules: boundary cones about every 5 m).
  double max_segment_m = 100.0;
  double max_path_length_m = 20'000.0;   ///< a boundary or centerline at most this long
  std::size_t max_samples = 4'000'000;   ///< points of one resampled polyline

  bool valid(std::string* why) const {
    auto fail = [&](const char* msg) {
      if (why) *why = msg;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(max_abs_coordinate_m)) return fail("max_abs_coordinate_m must be finite and > 0");
    if (max_cones < 1) return fail("max_cones must be >= 1");
    if (!(std::isfinite(duplicate_distance_m) && duplicate_distance_m >= 0.0))
      return fail("duplicate_distance_m must be finite and >= 0");
    if (!pos(max_segment_m)) return fail("max_segment_m must be finite and > 0");
    if (!pos(max_path_length_m)) return fail("max_path_length_m must be finite and > 0");
    if (max_samples < 3) return fail("max_samples must be >= 3");
    return true;
  }
};

/// The simulator's limits: those of the readers, and at most 20 000 cones (a
/// 20 km lap with a cone every 2 m on both sides; every sensor frame looks at them).
inline GeometryLimits simulation_geometry_limits() {
  GeometryLimits l;
  l.max_cones = 20'000;
  return l;
}

namespace detail {
inline std::string geometry_message(GeometryRule rule, const std::string& what) {
  return std::string(to_string(rule)).append(": ").append(what);
}
inline std::string format_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
inline std::string format_point(const Eigen::Vector2d& p) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}
}  // namespace detail

/// "<rule>: ..." when the coordinate value `v` (named `what`) breaks the finite
/// or extent rule; empty when it is fine. For readers, which add file and line.
inline std::string coordinate_violation(double v, std::string_view what, const GeometryLimits& limits) {
  if (!std::isfinite(v))
    return detail::geometry_message(GeometryRule::finite, std::string(what) + " is not finite");
  if (std::abs(v) > limits.max_abs_coordinate_m)
    return detail::geometry_message(
        GeometryRule::extent, std::string(what) + " = " + detail::format_number(v) + " m is outside +-" +
                                  detail::format_number(limits.max_abs_coordinate_m) +
                                  " m (GeometryLimits::max_abs_coordinate_m)");
  return {};
}

/// The cone_count message for `count` cones ("" when within the limit).
inline std::string cone_count_violation(std::size_t count, const GeometryLimits& limits) {
  if (count <= limits.max_cones) return {};
  return detail::geometry_message(GeometryRule::cone_count,
                                  "more than " + std::to_string(limits.max_cones) +
                                      " cones (GeometryLimits::max_cones)");
}

/// finite, extent and cone_count over every coordinate of the track: cones,
/// virtual boundary, timekeeping lines, start pose, centerline.
inline Status check_track_coordinates(const Track& track, const GeometryLimits& limits) {
  auto bad = [](const std::string& m) { return Status(StatusCode::invalid_argument, m); };
  if (const auto m = cone_count_violation(track.cone_count(), limits); !m.empty())
    return bad(m + ": the track has " + std::to_string(track.cone_count()));
  auto point = [&](const Eigen::Vector2d& p, const std::string& what) {
    for (int k = 0; k < 2; ++k)
      if (auto m = coordinate_violation(p[k], what + (k == 0 ? " x" : " y"), limits); !m.empty())
        return m;
    return std::string();
  };
  for (const auto& list : track.cones)
    for (std::size_t i = 0; i < list.size(); ++i)
      if (auto m = point(list[i].position, std::string(to_string(list[i].color)) + " cone " + std::to_string(i));
          !m.empty())
        return bad(m);
  for (std::size_t i = 0; i < track.virtual_boundary.size(); ++i)
    if (auto m = point(track.virtual_boundary[i], "virtual boundary point " + std::to_string(i)); !m.empty())
      return bad(m);
  for (std::size_t i = 0; i < track.timekeeping.size(); ++i)
    for (const auto& p : {track.timekeeping[i].a, track.timekeeping[i].b})
      if (auto m = point(p, "timekeeping line " + std::to_string(i)); !m.empty()) return bad(m);
  if (auto m = point(track.start.translation(), "start pose"); !m.empty()) return bad(m);
  if (!std::isfinite(track.start.yaw))
    return bad(detail::geometry_message(GeometryRule::finite, "start pose yaw is not finite"));
  if (track.centerline)
    for (std::size_t i = 0; i < track.centerline->size(); ++i) {
      const auto& c = (*track.centerline)[i];
      if (auto m = point({c.x, c.y}, "centerline point " + std::to_string(i)); !m.empty()) return bad(m);
    }
  return {};
}

/// distinct_points: at least 2 of `pts` further apart than duplicate_distance_m.
inline Status check_distinct_points(const std::vector<Eigen::Vector2d>& pts, std::string_view what,
                                    const GeometryLimits& limits) {
  for (std::size_t i = 1; i < pts.size(); ++i)
    if ((pts[i] - pts[0]).norm() > limits.duplicate_distance_m) return {};
  std::string m = std::string(what) + " has " + (pts.empty() ? "no points" : "1 distinct point");
  if (pts.size() > 1)
    m += " (" + std::to_string(pts.size()) + " cones within " +
         detail::format_number(limits.duplicate_distance_m) + " m of " + detail::format_point(pts[0]) + ")";
  return Status(StatusCode::invalid_argument,
                detail::geometry_message(GeometryRule::distinct_points, m + "; it needs at least 2"));
}

/// segment_length and path_length of the polyline `pts` in its order (closing
/// segment included when `closed`).
inline Status check_polyline(const std::vector<Eigen::Vector2d>& pts, bool closed, std::string_view what,
                             const GeometryLimits& limits) {
  double length = 0.0;
  const std::size_t n = pts.size();
  const std::size_t segments = closed && n > 2 ? n : (n > 0 ? n - 1 : 0);
  for (std::size_t i = 0; i < segments; ++i) {
    const Eigen::Vector2d& a = pts[i];
    const Eigen::Vector2d& b = pts[(i + 1) % n];
    const double d = (b - a).norm();
    if (d > limits.max_segment_m)
      return Status(StatusCode::invalid_argument,
                    detail::geometry_message(
                        GeometryRule::segment_length,
                        std::string(what) + ": " + detail::format_number(d) + " m between " +
                            detail::format_point(a) + " and " + detail::format_point(b) + " > " +
                            detail::format_number(limits.max_segment_m) + " m (GeometryLimits::max_segment_m)"));
    length += d;
  }
  if (length > limits.max_path_length_m)
    return Status(StatusCode::invalid_argument,
                  detail::geometry_message(GeometryRule::path_length,
                                           std::string(what) + " is " + detail::format_number(length) +
                                               " m long > " + detail::format_number(limits.max_path_length_m) +
                                               " m (GeometryLimits::max_path_length_m)"));
  return {};
}

/// sample_count: resampling `length_m` every `spacing_m` stays within max_samples.
inline Status check_sample_count(double length_m, double spacing_m, std::string_view what,
                                 const GeometryLimits& limits) {
  const double samples = length_m / spacing_m;
  if (std::isfinite(samples) && samples >= 0.0 && samples + 1.0 <= static_cast<double>(limits.max_samples))
    return {};
  return Status(StatusCode::invalid_argument,
                detail::geometry_message(GeometryRule::sample_count,
                                         std::string(what) + ": " + detail::format_number(length_m) +
                                             " m every " + detail::format_number(spacing_m) + " m is more than " +
                                             std::to_string(limits.max_samples) +
                                             " samples (GeometryLimits::max_samples)"));
}

}  // namespace fsd
