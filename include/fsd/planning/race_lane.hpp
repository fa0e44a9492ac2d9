// SPDX-License-Identifier: MIT
#pragma once
// The lane a racing line may use: a smooth reference line sampled at nearly equal
// spacing, its unit left normals, and for every sample the range of lateral offsets
// [-right_m, left_m] at which the car's centre keeps `cone_radius_m + overall_width/2 +
// margin_m` from both boundaries. The boundaries are the cone lines of each side (the
// cones joined in their order along the lap, as the rules draw the track's edge), so a
// line never cuts between two cones of a boundary.
//
// The offset range is measured along the reference's normal but the clearance is the
// true distance to the boundary polyline: where the normal crosses a boundary at a
// shallow angle (a corner whose boundary is not parallel to the reference) the offset
// range shrinks accordingly.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/planning/centerline_spline.hpp"

namespace fsd::planning {

struct RaceLaneOptions {
  double spacing_m = 1.0;                 ///< sample spacing of the lane along its reference line
  double reference_knot_spacing_m = 2.0;  ///< the reference is a spline through the centerline resampled this far apart
  double cone_radius_m = 0.114;           ///< base radius of a boundary cone (small cone: 228 mm base)
  double margin_m = 0.1;                  ///< kept between the car's side and a cone's base
  double max_half_width_m = 10.0;         ///< farthest a boundary is searched from the reference
  double search_step_m = 0.05;            ///< offset step of the clearance scan (then bisected)

  bool valid(std::string* why = nullptr) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(spacing_m)) return fail("race lane: spacing_m must be finite and > 0");
    if (!pos(reference_knot_spacing_m)) return fail("race lane: reference_knot_spacing_m must be finite and > 0");
    if (!(std::isfinite(cone_radius_m) && cone_radius_m >= 0.0)) return fail("race lane: cone_radius_m must be >= 0");
    if (!(std::isfinite(margin_m) && margin_m >= 0.0)) return fail("race lane: margin_m must be finite and >= 0");
    if (!pos(max_half_width_m)) return fail("race lane: max_half_width_m must be finite and > 0");
    if (!pos(search_step_m) || search_step_m > 0.5) return fail("race lane: search_step_m must be in (0, 0.5]");
    return true;
  }
};

struct RaceLane {
  bool closed = true;
  std::vector<Eigen::Vector2d> reference;  ///< samples of the reference line
  std::vector<Eigen::Vector2d> normal;     ///< unit left normal of the reference at each sample
  std::vector<double> left_m;              ///< largest offset (left positive) the car's centre may take
  std::vector<double> right_m;             ///< the offset may go down to -right_m
  int narrow_samples = 0;                  ///< samples where the car does not fit: left = -right = the widest-clearance offset
  std::size_t size() const noexcept { return reference.size(); }
  Eigen::Vector2d point(std::size_t i, double offset_m) const noexcept { return reference[i] + offset_m * normal[i]; }
};

namespace detail {

/// The segments of `line` that come within `radius` of `centre` (as a short polyline list
/// of point pairs), so the clearance scan at one sample looks only at its neighbourhood.
inline void nearby_segments(const std::vector<Eigen::Vector2d>& line, bool closed, const Eigen::Vector2d& centre,
                            double radius, std::vector<Eigen::Vector2d>& out) {
  out.clear();
  const std::size_t n = line.size();
  const std::size_t segs = closed ? n : (n == 0 ? 0 : n - 1);
  for (std::size_t i = 0; i < segs; ++i) {
    const Eigen::Vector2d a = line[i], ab = line[(i + 1) % n] - a;
    const double t = std::clamp((centre - a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
    if ((a + t * ab - centre).norm() > radius) continue;
    out.push_back(a);
    out.push_back(a + ab);
  }
}

inline double segments_distance(const std::vector<Eigen::Vector2d>& pairs, const Eigen::Vector2d& q) noexcept {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < pairs.size(); k += 2) {
    const Eigen::Vector2d a = pairs[k], ab = pairs[k + 1] - a;
    const double t = std::clamp((q - a).dot(ab) / std::max(ab.squaredNorm(), 1e-18), 0.0, 1.0);
    best = std::min(best, (a + t * ab - q).norm());
  }
  return best;
}

/// Smallest t > 0 at which c + t m crosses a segment of `line` (closed: the last point
/// joins the first); `reach` when it crosses none within reach.
inline double ray_crossing(const std::vector<Eigen::Vector2d>& line, bool closed, const Eigen::Vector2d& c,
                           const Eigen::Vector2d& m, double reach) noexcept {
  double best = reach;
  const std::size_t n = line.size();
  const std::size_t segs = closed ? n : n - 1;
  for (std::size_t i = 0; i < segs; ++i) {
    const Eigen::Vector2d a = line[i], e = line[(i + 1) % n] - a, r = a - c;
    const double den = m.x() * e.y() - m.y() * e.x();  // cross(m, e)
    if (std::abs(den) < 1e-12) continue;
    const double t = (r.x() * e.y() - r.y() * e.x()) / den;  // cross(r, e) / cross(m, e)
    const double u = (r.x() * m.y() - r.y() * m.x()) / den;  // cross(r, m) / cross(m, e)
    if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best;
}

/// Offset range [lo, hi] along the normal m through c, between the crossings t_min < 0 <
/// t_max of the two boundaries, in which the clearance to both (nearby segments `left`,
/// `right`) is at least rho: the contiguous run around the offset of the largest
/// clearance, found by a scan of `step` and bisected at both ends. Returns false (and the
/// widest-clearance offset as both ends) when no offset has the clearance.
inline bool clearance_range(const std::vector<Eigen::Vector2d>& left, const std::vector<Eigen::Vector2d>& right,
                            const Eigen::Vector2d& c, const Eigen::Vector2d& m, double rho, double t_min,
                            double t_max, double step, double& lo, double& hi) {
  auto clearance = [&](double t) {
    const Eigen::Vector2d q = c + t * m;
    return std::min(segments_distance(left, q), segments_distance(right, q));
  };
  const auto steps = static_cast<int>(std::ceil((t_max - t_min) / step));
  std::vector<double> d(static_cast<std::size_t>(steps) + 1);
  int best = 0;
  for (int k = 0; k <= steps; ++k) {
    d[static_cast<std::size_t>(k)] = clearance(std::min(t_max, t_min + k * step));
    if (d[static_cast<std::size_t>(k)] > d[static_cast<std::size_t>(best)]) best = k;
  }
  auto t_of = [&](int k) { return std::min(t_max, t_min + k * step); };
  if (d[static_cast<std::size_t>(best)] < rho) {
    lo = hi = t_of(best);
    return false;
  }
  auto edge = [&](int dir) {
    int k = best;
    while (k + dir >= 0 && k + dir <= steps && d[static_cast<std::size_t>(k + dir)] >= rho) k += dir;
    double a = t_of(k), b = t_of(std::clamp(k + dir, 0, steps));
    for (int it = 0; it < 20 && a != b; ++it) {
      const double mid = 0.5 * (a + b);
      (clearance(mid) >= rho ? a : b) = mid;
    }
    return a;
  };
  hi = edge(1);
  lo = edge(-1);
  return true;
}

}  // namespace detail

/// The lane between the cone lines `left_boundary` (blue, in driving order) and
/// `right_boundary` (yellow), sampled along `reference` from its progress 0 every
/// `spacing_m` (rounded so the length is a whole number of samples). The offsets are along
/// the reference's own normals. Errors name the bad input: an empty reference, a bad
/// spacing, a boundary with fewer than 2 cones, non-finite coordinates, invalid options or
/// vehicle.
inline Expected<RaceLane> make_race_lane_on(const CenterlineSpline& reference, double spacing_m,
                                            const std::vector<Eigen::Vector2d>& left_boundary,
                                            const std::vector<Eigen::Vector2d>& right_boundary,
                                            const VehicleParams& car, const RaceLaneOptions& o = {}) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, why);
  if (!car.valid(&why)) return Status(StatusCode::invalid_argument, "race lane: vehicle: " + why);
  if (reference.empty()) return Status(StatusCode::invalid_argument, "race lane: the reference is empty");
  if (!(std::isfinite(spacing_m) && spacing_m > 0.0))
    return Status(StatusCode::invalid_argument, "race lane: the sample spacing must be finite and > 0");
  if (left_boundary.size() < 2 || right_boundary.size() < 2)
    return Status(StatusCode::invalid_argument, "race lane: each boundary needs at least 2 cones");
  for (const auto* pts : {&left_boundary, &right_boundary})
    for (const auto& p : *pts)
      if (!p.allFinite()) return Status(StatusCode::invalid_argument, "race lane: a point is not finite");
  const bool closed = reference.closed();
  const double length = reference.length_m();
  const auto n = static_cast<std::size_t>(std::max(closed ? 3.0 : 1.0, std::round(length / spacing_m)));
  const std::size_t samples = closed ? n : n + 1;
  RaceLane lane;
  lane.closed = closed;
  const double rho = o.cone_radius_m + 0.5 * car.overall_width_m + o.margin_m;
  std::vector<Eigen::Vector2d> near_left, near_right;
  for (std::size_t i = 0; i < samples; ++i) {
    const double s = length * static_cast<double>(i) / static_cast<double>(n);
    const Eigen::Vector2d c = reference.position(s);
    const Eigen::Vector2d d = reference.derivative(s).normalized();
    const Eigen::Vector2d m(-d.y(), d.x());
    const double t_max = detail::ray_crossing(left_boundary, closed, c, m, o.max_half_width_m);
    const double t_min = -detail::ray_crossing(right_boundary, closed, c, -m, o.max_half_width_m);
    const double near = std::max(t_max, -t_min) + rho;
    detail::nearby_segments(left_boundary, closed, c, near, near_left);
    detail::nearby_segments(right_boundary, closed, c, near, near_right);
    double lo = 0.0, hi = 0.0;
    if (near_left.empty() || near_right.empty() ||
        !detail::clearance_range(near_left, near_right, c, m, rho, t_min, t_max, o.search_step_m, lo, hi))
      ++lane.narrow_samples;
    lane.reference.push_back(c);
    lane.normal.push_back(m);
    lane.left_m.push_back(hi);
    lane.right_m.push_back(-lo);
  }
  return lane;
}

/// The lane between the cone lines around a centerline (>= 3 points for a closed lane,
/// >= 2 for an open one; the closing point not repeated): the reference is a spline
/// through the centerline resampled every reference_knot_spacing_m, sampled every
/// spacing_m (make_race_lane_on).
inline Expected<RaceLane> make_race_lane(const std::vector<Eigen::Vector2d>& centerline, bool closed,
                                         const std::vector<Eigen::Vector2d>& left_boundary,
                                         const std::vector<Eigen::Vector2d>& right_boundary, const VehicleParams& car,
                                         const RaceLaneOptions& o = {}) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, why);
  for (const auto& p : centerline)
    if (!p.allFinite()) return Status(StatusCode::invalid_argument, "race lane: a point is not finite");
  const std::vector<Eigen::Vector2d> knots = resample_polyline(centerline, closed, o.reference_knot_spacing_m);
  auto spline = CenterlineSpline::fit(knots, closed);
  if (!spline) return Status(spline.error().code(), "race lane: reference: " + spline.error().message());
  return make_race_lane_on(*spline, o.spacing_m, left_boundary, right_boundary, car, o);
}

}  // namespace fsd::planning
