// SPDX-License-Identifier: MIT
#pragma once
// True centerline of a layout that ships without one (PacSim, EUFS): merge
// cones listed twice and put both boundaries in driving order (whatever order
// the file lists them in, fsd/core/boundary_order.hpp; a closed lap starting at
// the cones nearest the start pose), check their geometry
// (fsd/core/geometry_checks.hpp: >= 2 distinct points, bounded gaps, length and
// sample count), pair each point of the resampled left (blue) boundary with the
// closest point of the right (yellow) boundary, take midpoints, smooth lightly,
// and orient the result along the start pose.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "fsd/core/boundary_order.hpp"
#include "fsd/core/geometry_checks.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"

namespace fsd::sim {

namespace detail {
inline std::vector<Eigen::Vector2d> resample_polyline(const std::vector<Eigen::Vector2d>& pts,
                                                      bool closed, double step) {
  std::vector<Eigen::Vector2d> out;
  if (pts.size() < 2) return pts;
  std::vector<Eigen::Vector2d> p = pts;
  if (closed) p.push_back(pts.front());
  double carry = 0.0;
  out.push_back(p.front());
  for (std::size_t i = 1; i < p.size(); ++i) {
    const Eigen::Vector2d a = p[i - 1], b = p[i];
    const double len = (b - a).norm();
    double s = step - carry;
    while (s <= len) {
      out.push_back(a + (b - a) * (s / len));
      s += step;
    }
    carry = len - (s - step);
  }
  if (closed && out.size() > 2 && (out.back() - out.front()).norm() < 0.5 * step) out.pop_back();
  return out;
}

/// The geometry rules a boundary in driving order must meet before it is resampled every `step`.
inline Status check_boundary(const std::vector<Eigen::Vector2d>& pts, bool closed, double step,
                             const char* name, const GeometryLimits& limits) {
  if (Status s = check_polyline(pts, closed, name, limits); !s.ok()) return s;
  return check_sample_count(polyline_length(pts, closed), step, name, limits);
}

inline double signed_area(const std::vector<Eigen::Vector2d>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& u = p[i];
    const Eigen::Vector2d& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

/// Closed boundaries in a form that does not depend on where or in which
/// direction a file lists them: driving direction (blue on the left, so
/// counter-clockwise when blue is the inner boundary), each starting at its
/// cone nearest the start pose.
inline void canonical_loops(std::vector<Eigen::Vector2d>& left, std::vector<Eigen::Vector2d>& right,
                            const Eigen::Vector2d& start) {
  const double al = signed_area(left), ar = signed_area(right);
  const double sign = std::abs(al) < std::abs(ar) ? 1.0 : -1.0;  // + = counter-clockwise
  for (auto* side : {&left, &right}) {
    auto& v = *side;
    if (signed_area(v) * sign < 0.0) std::reverse(v.begin(), v.end());
    std::size_t first = 0;
    for (std::size_t i = 1; i < v.size(); ++i)
      if ((v[i] - start).squaredNorm() < (v[first] - start).squaredNorm()) first = i;
    std::rotate(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(first), v.end());
  }
}

/// Each point of L with the closest point of R, searched near the previous
/// match only, so the pairing walks along the lane and never jumps to a
/// neighbouring part of the track; midpoints with half the gap as widths.
inline std::vector<CenterlinePoint> pair_boundaries(const std::vector<Eigen::Vector2d>& L,
                                                    const std::vector<Eigen::Vector2d>& R, bool closed) {
  const std::size_t nr = R.size();
  std::vector<CenterlinePoint> mid;
  mid.reserve(L.size());
  std::size_t prev = 0;
  for (std::size_t i = 0; i < L.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_j = prev;
    const std::size_t window = i == 0 ? nr : std::min<std::size_t>(nr, 80);
    const std::size_t start = i == 0 ? 0 : (prev + nr - std::min(prev, window / 4)) % nr;
    for (std::size_t k = 0; k < window; ++k) {
      const std::size_t j = closed ? (start + k) % nr : std::min(start + k, nr - 1);
      const double d = (L[i] - R[j]).squaredNorm();
      if (d < best) {
        best = d;
        best_j = j;
      }
    }
    prev = best_j;
    const Eigen::Vector2d m = 0.5 * (L[i] + R[best_j]);
    const double half = 0.5 * std::sqrt(best);
    mid.push_back({m.x(), m.y(), half, half});
  }
  return mid;
}

/// Light smoothing (weights 1/4, 1/2, 1/4) removes the kinks of pairing. A
/// wider average would pull tight hairpins (radius ~3 m) towards their apex.
inline std::vector<CenterlinePoint> smooth_lightly(const std::vector<CenterlinePoint>& mid, bool closed) {
  std::vector<CenterlinePoint> smooth = mid;
  const std::size_t n = mid.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!closed && (i == 0 || i + 1 == n)) continue;
    const auto& a = mid[(i + n - 1) % n];
    const auto& c = mid[(i + 1) % n];
    smooth[i].x = 0.25 * a.x + 0.5 * mid[i].x + 0.25 * c.x;
    smooth[i].y = 0.25 * a.y + 0.5 * mid[i].y + 0.25 * c.y;
  }
  return smooth;
}

/// Starts a closed centerline at its point closest to the start pose, and
/// turns any centerline to run along the start heading.
inline void orient_to_start(std::vector<CenterlinePoint>& c, const Pose2d& start, bool closed) {
  const std::size_t n = c.size();
  if (closed) {
    std::size_t i0 = 0;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const double d = (Eigen::Vector2d(c[i].x, c[i].y) - start.translation()).squaredNorm();
      if (d < best) {
        best = d;
        i0 = i;
      }
    }
    std::rotate(c.begin(), c.begin() + static_cast<long>(i0), c.end());
  }
  const Eigen::Vector2d d(c[1].x - c[0].x, c[1].y - c[0].y);
  const Eigen::Vector2d fwd(std::cos(start.yaw), std::sin(start.yaw));
  if (d.dot(fwd) < 0.0) {
    std::reverse(c.begin(), c.end());
    if (closed) std::rotate(c.begin(), c.end() - 1, c.end());
    for (auto& q : c) std::swap(q.width_left_m, q.width_right_m);
  }
}

/// Open layouts (acceleration): the blue/yellow boundaries end at the finish;
/// the exit lane is marked by orange cones only. Extends the centerline along
/// its final heading past the farthest cone so the car can brake in it.
inline Status extend_exit_lane(std::vector<CenterlinePoint>& c, const Track& track, double spacing_m,
                               const GeometryLimits& limits) {
  const CenterlinePoint last = c.back();
  const Eigen::Vector2d end(last.x, last.y);
  const Eigen::Vector2d dir = (end - Eigen::Vector2d(c[c.size() - 2].x, c[c.size() - 2].y)).normalized();
  double reach = 0.0;
  for (const auto& cls : track.cones)
    for (const auto& cone : cls) reach = std::max(reach, (cone.position - end).dot(dir));
  if (Status st = check_sample_count(reach + 5.0, spacing_m, "exit lane of the centerline", limits); !st.ok())
    return st;
  for (double d = spacing_m; d <= reach + 5.0; d += spacing_m)
    c.push_back({last.x + d * dir.x(), last.y + d * dir.y(), last.width_left_m, last.width_right_m});
  return {};
}
}  // namespace detail

/// The centerline of `input` derived from its cones (see the header comment);
/// the same for any order of its boundary lists.
inline Expected<std::vector<CenterlinePoint>> centerline_from_cones(const Track& input, double spacing_m = 0.5,
                                                                    const GeometryLimits& limits = {}) {
  if (!(std::isfinite(spacing_m) && spacing_m > 0.0))
    return Status(StatusCode::invalid_argument, "centerline_from_cones: spacing_m must be finite and > 0");
  if (Status s = check_track_coordinates(input, limits); !s.ok()) return s;
  for (auto [color, name] : {std::pair{ConeColor::blue, "left (blue) boundary"},
                             std::pair{ConeColor::yellow, "right (yellow) boundary"}})
    if (Status s = check_distinct_points(input.positions(color), name, limits); !s.ok()) return s;
  const Track track = order_track(input, limits.duplicate_distance_m).track;
  auto left = track.positions(ConeColor::blue);
  auto right = track.positions(ConeColor::yellow);
  if (track.closed) detail::canonical_loops(left, right, track.start.translation());
  if (Status s = detail::check_boundary(left, track.closed, spacing_m, "left (blue) boundary", limits); !s.ok())
    return s;
  if (Status s = detail::check_boundary(right, track.closed, 0.5 * spacing_m, "right (yellow) boundary", limits);
      !s.ok())
    return s;
  const auto L = detail::resample_polyline(left, track.closed, spacing_m);
  const auto R = detail::resample_polyline(right, track.closed, spacing_m * 0.5);
  if (L.size() < 2 || R.size() < 2)
    return Status(StatusCode::invalid_argument, "the boundaries are too short to derive a centerline (< " +
                                                    std::to_string(spacing_m) + " m)");
  auto c = detail::smooth_lightly(detail::pair_boundaries(L, R, track.closed), track.closed);
  detail::orient_to_start(c, track.start, track.closed);
  if (!track.closed)
    if (Status s = detail::extend_exit_lane(c, track, spacing_m, limits); !s.ok()) return s;
  return c;
}

}  // namespace fsd::sim
