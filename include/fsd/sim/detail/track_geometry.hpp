// SPDX-License-Identifier: MIT
#pragma once
// Small planar geometry kernels shared by the track rules checker, the track
// generator and the standard layouts. Plain doubles (fast in Debug builds too).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fsd/core/menger_curvature.hpp"

namespace fsd::sim::detail {

struct P2 {
  double x = 0.0, y = 0.0;
};

inline P2 operator-(P2 a, P2 b) noexcept { return {a.x - b.x, a.y - b.y}; }
inline P2 operator+(P2 a, P2 b) noexcept { return {a.x + b.x, a.y + b.y}; }
inline P2 operator*(double s, P2 a) noexcept { return {s * a.x, s * a.y}; }
inline double dot(P2 a, P2 b) noexcept { return a.x * b.x + a.y * b.y; }
inline double cross(P2 a, P2 b) noexcept { return a.x * b.y - a.y * b.x; }
inline double norm(P2 a) noexcept { return std::sqrt(a.x * a.x + a.y * a.y); }  // not hypot: 10x slower
inline double dist(P2 a, P2 b) noexcept { return norm(a - b); }

/// Distance from p to the segment [a, b].
inline double point_segment_distance(P2 p, P2 a, P2 b) noexcept {
  const P2 ab = b - a;
  const double l2 = dot(ab, ab);
  double t = l2 > 0.0 ? dot(p - a, ab) / l2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return dist(p, a + t * ab);
}

/// Distance from p to the circular arc from a to b with signed curvature
/// kappa (> 0: the arc turns left going from a to b). Falls back to the
/// straight segment for tiny curvature; curvature too high for the chord is
/// clamped to a half circle.
inline double point_arc_distance(P2 p, P2 a, P2 b, double kappa) noexcept {
  const P2 ab = b - a;
  const double c = norm(ab);
  if (c <= 0.0 || std::abs(kappa) * c < 1e-4) return point_segment_distance(p, a, b);
  const double r = std::max(1.0 / std::abs(kappa), 0.5 * c);
  const double h = std::sqrt(std::max(r * r - 0.25 * c * c, 0.0));  // centre to chord
  const P2 m = 0.5 * (a + b);
  const P2 left{-ab.y / c, ab.x / c};
  const double sgn = kappa > 0.0 ? 1.0 : -1.0;
  const P2 centre = m + (sgn * h) * left;
  // Arc midpoint lies on the far side of the chord from the centre.
  const P2 mid_dir = (-sgn) * left;
  const P2 v = p - centre;
  const double lv = norm(v);
  const double half_angle = std::asin(std::min(1.0, 0.5 * c / r));
  if (lv > 0.0) {
    const double cos_ang = dot(v, mid_dir) / lv;
    if (cos_ang >= std::cos(half_angle)) return std::abs(r - lv);
  }
  return std::min(dist(p, a), dist(p, b));
}

/// True when segments [a, b] and [c, d] intersect (touching counts).
inline bool segments_intersect(P2 a, P2 b, P2 c, P2 d) noexcept {
  // Bounding-box reject first: most pairs are far apart.
  if (std::max(a.x, b.x) < std::min(c.x, d.x) || std::max(c.x, d.x) < std::min(a.x, b.x) ||
      std::max(a.y, b.y) < std::min(c.y, d.y) || std::max(c.y, d.y) < std::min(a.y, b.y))
    return false;
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on_seg = [](P2 p, P2 q, P2 r) {  // r collinear with [p, q] and inside its box
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  return (d1 == 0 && on_seg(a, b, c)) || (d2 == 0 && on_seg(a, b, d)) ||
         (d3 == 0 && on_seg(c, d, a)) || (d4 == 0 && on_seg(c, d, b));
}

/// Intersection point of two segments known to intersect properly.
inline P2 segment_intersection_point(P2 a, P2 b, P2 c, P2 d) noexcept {
  const P2 r = b - a, s = d - c;
  const double den = cross(r, s);
  if (den == 0.0) return a;
  const double t = cross(c - a, s) / den;
  return a + t * r;
}

/// fsd::menger_curvature on P2 points (positive = left turn).
inline double menger_curvature(P2 a, P2 b, P2 c) noexcept {
  return fsd::menger_curvature(Eigen::Vector2d(a.x, a.y), Eigen::Vector2d(b.x, b.y), Eigen::Vector2d(c.x, c.y));
}

/// Cumulative arc length at each vertex (s[0] = 0).
inline std::vector<double> cumulative_length(const std::vector<P2>& pts) {
  std::vector<double> s(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) s[i] = s[i - 1] + dist(pts[i - 1], pts[i]);
  return s;
}

/// Deterministic, platform-independent random numbers (SplitMix64): the
/// standard distributions are implementation-defined, this is not.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi].
  int uniform_int(int lo, int hi) noexcept {
    const auto span = static_cast<std::uint64_t>(hi - lo + 1);
    return lo + static_cast<int>(next() % span);
  }

 private:
  std::uint64_t state_;
};

}  // namespace fsd::sim::detail
