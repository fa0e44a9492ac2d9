#pragma once
// True centerline of a layout that ships without one (PacSim, EUFS): pair each
// point of the resampled left (blue) boundary with the closest point of the
// right (yellow) boundary, take midpoints, smooth lightly, and orient the result
// along the start pose.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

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
  if (closed && (out.back() - out.front()).norm() < 0.5 * step) out.pop_back();
  return out;
}
}  // namespace detail

inline Expected<std::vector<CenterlinePoint>> centerline_from_cones(const Track& track,
                                                                    double spacing_m = 0.5) {
  const auto left = track.positions(ConeColor::blue);
  const auto right = track.positions(ConeColor::yellow);
  if (left.size() < 2 || right.size() < 2)
    return Status(StatusCode::invalid_argument,
                  "need at least 2 blue and 2 yellow cones to derive a centerline");
  const auto L = detail::resample_polyline(left, track.closed, spacing_m);
  const auto R = detail::resample_polyline(right, track.closed, spacing_m * 0.5);
  const std::size_t nr = R.size();
  std::vector<CenterlinePoint> mid;
  mid.reserve(L.size());
  // Search the right boundary near the previous match only, so the pairing walks
  // along the lane and never jumps to a neighbouring part of the track.
  std::size_t prev = 0;
  for (std::size_t i = 0; i < L.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_j = prev;
    const std::size_t window = i == 0 ? nr : std::min<std::size_t>(nr, 80);
    const std::size_t start = i == 0 ? 0 : (prev + nr - std::min(prev, window / 4)) % nr;
    for (std::size_t k = 0; k < window; ++k) {
      const std::size_t j = track.closed ? (start + k) % nr : std::min(start + k, nr - 1);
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
  // Light smoothing (weights 1/4, 1/2, 1/4) removes the kinks of pairing. A
  // wider average would pull tight hairpins (radius ~3 m) towards their apex.
  std::vector<CenterlinePoint> smooth = mid;
  const std::size_t n = mid.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!track.closed && (i == 0 || i + 1 == n)) continue;
    const auto& a = mid[(i + n - 1) % n];
    const auto& c = mid[(i + 1) % n];
    smooth[i].x = 0.25 * a.x + 0.5 * mid[i].x + 0.25 * c.x;
    smooth[i].y = 0.25 * a.y + 0.5 * mid[i].y + 0.25 * c.y;
  }
  // Start at the point closest to the start pose, heading along it.
  const Eigen::Vector2d start = track.start.translation();
  std::size_t i0 = 0;
  if (track.closed) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      const double d = (Eigen::Vector2d(smooth[i].x, smooth[i].y) - start).squaredNorm();
      if (d < best) {
        best = d;
        i0 = i;
      }
    }
    std::rotate(smooth.begin(), smooth.begin() + static_cast<long>(i0), smooth.end());
  }
  const Eigen::Vector2d d(smooth[1].x - smooth[0].x, smooth[1].y - smooth[0].y);
  const Eigen::Vector2d fwd(std::cos(track.start.yaw), std::sin(track.start.yaw));
  if (d.dot(fwd) < 0.0) {
    std::reverse(smooth.begin(), smooth.end());
    if (track.closed) std::rotate(smooth.begin(), smooth.end() - 1, smooth.end());
    for (auto& q : smooth) std::swap(q.width_left_m, q.width_right_m);
  }
  // Open layouts (acceleration): the blue/yellow boundaries end at the finish;
  // the exit lane is marked by orange cones only. Extend the centerline along
  // its final heading past the farthest cone so the car can brake in it.
  if (!track.closed && smooth.size() >= 2) {
    const CenterlinePoint last = smooth.back();
    const Eigen::Vector2d end(last.x, last.y);
    const Eigen::Vector2d dir = (end - Eigen::Vector2d(smooth[smooth.size() - 2].x, smooth[smooth.size() - 2].y)).normalized();
    double reach = 0.0;
    for (const auto& cls : track.cones)
      for (const auto& c : cls) reach = std::max(reach, (c.position - end).dot(dir));
    for (double d = spacing_m; d <= reach + 5.0; d += spacing_m)
      smooth.push_back({last.x + d * dir.x(), last.y + d * dir.y(), last.width_left_m, last.width_right_m});
  }
  return smooth;
}

}  // namespace fsd::sim
