// SPDX-License-Identifier: MIT
#pragma once
// One boundary of a layout as the rules checker measures it (see
// fsd/sim/track_rules.hpp): cumulative arc length, curvature at each cone over
// an arc-length window, segment curvatures, lane width to the opposite
// boundary, and the orientation of both sides. All O(n log n).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/kd_tree.hpp"
#include "fsd/sim/detail/segment_grid.hpp"
#include "fsd/sim/detail/track_geometry.hpp"

namespace fsd::sim::detail {

/// One boundary with per-cone measurements.
struct Boundary {
  std::vector<P2> p;
  std::vector<double> s;  ///< cumulative arc length at each cone
  double length = 0.0;    ///< including the closing segment when closed
  bool closed = false;
  std::vector<double> kappa;      ///< signed curvature (left turn > 0)
  std::vector<double> turn;       ///< signed turning angle at the cone
  std::vector<double> width;      ///< distance to the opposite boundary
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
  /// Arc length of cone index m in [-n, n): before cone 0 it continues backwards over the closing segment.
  double s_ext(std::ptrdiff_t m) const {
    return m >= 0 ? s[static_cast<std::size_t>(m)] : s[static_cast<std::size_t>(m + static_cast<std::ptrdiff_t>(n()))] - length;
  }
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

/// Steps back (dir -1) or forward (dir +1) from cone i to the nearest cone at
/// least `window` away along the boundary, at most n/2 steps (and not past an
/// open boundary's end): the first k with arc >= window, by binary search.
inline std::size_t window_steps(const Boundary& b, std::size_t i, double window, int dir) {
  const auto n = static_cast<std::ptrdiff_t>(b.n());
  const auto ii = static_cast<std::ptrdiff_t>(i);
  std::ptrdiff_t kmax = n / 2;
  if (!b.closed) kmax = std::min(kmax, dir < 0 ? ii : n - 1 - ii);
  auto arc_of = [&](std::ptrdiff_t k) {
    const std::ptrdiff_t m = ii + dir * k;
    return dir < 0 ? b.s_ext(ii) - b.s_ext(m) : (m < n ? b.s[static_cast<std::size_t>(m)] : b.s[static_cast<std::size_t>(m - n)] + b.length) - b.s[i];
  };
  std::ptrdiff_t lo = 1, hi = kmax;  // smallest k in [1, kmax] with arc_of(k) >= window, else kmax
  if (kmax < 1) return 0;
  if (arc_of(kmax) < window) return static_cast<std::size_t>(kmax);
  while (lo < hi) {
    const std::ptrdiff_t mid = lo + (hi - lo) / 2;
    if (arc_of(mid) >= window) hi = mid;
    else lo = mid + 1;
  }
  return static_cast<std::size_t>(lo);
}

inline void compute_curvature(Boundary& b, double window) {
  const std::size_t n = b.n();
  b.kappa.assign(n, 0.0);
  b.turn.assign(n, 0.0);
  if (n < 3) return;
  for (std::size_t i = 0; i < n; ++i) {
    if (!b.closed && (i == 0 || i + 1 == n)) continue;
    const std::size_t j = (i + n - window_steps(b, i, window, -1) % n) % n;
    const std::size_t k = (i + window_steps(b, i, window, +1)) % n;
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

/// The box of segment j of b, grown by the bulge of its circular arc.
inline SegmentGrid::Box arc_box(const Boundary& b, std::size_t j) {
  const P2 a = b.p[j], c = b.p[b.next(j)];
  const double chord = dist(a, c), kappa = std::abs(b.seg_kappa[j]);
  double bulge = 0.0;
  if (chord > 0.0 && kappa * chord >= 1e-4) {
    const double r = std::max(1.0 / kappa, 0.5 * chord);
    bulge = r - std::sqrt(std::max(r * r - 0.25 * chord * chord, 0.0));
  }
  return {{std::min(a.x, c.x) - bulge, std::min(a.y, c.y) - bulge}, {std::max(a.x, c.x) + bulge, std::max(a.y, c.y) + bulge}};
}

/// Fills a.width with the distance from each cone of `a` to the arc-interpolated
/// `other` boundary, searching only the part of `other` within
/// +-window_fraction of the lap (aligned at a's first cone) and within
/// `max_width` (farther: infinity, "not measured"). Grid search with a radius
/// doubling from one cell: every segment within the radius is seen, so once
/// the best distance is within it, the answer is exact.
inline void compute_width(Boundary& a, const Boundary& other, double window_fraction, double max_width) {
  const std::size_t n = a.n();
  a.width.assign(n, std::numeric_limits<double>::infinity());
  const std::size_t m = other.segments();
  if (n == 0 || m == 0) return;
  const double la = a.length > 0.0 ? a.length : 1.0;
  const double lo = other.length > 0.0 ? other.length : 1.0;
  // Align the starts: the opposite cone nearest to a's first cone is fraction 0.
  std::size_t o0 = 0;
  double best0 = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < other.n(); ++j)
    if (const double d = dist(a.p[0], other.p[j]); d < best0) {
      best0 = d;
      o0 = j;
    }
  const bool cyclic = a.closed && other.closed;
  std::vector<double> f0(m), f1(m);  // fractions of the lap at both ends of each opposite segment
  std::vector<SegmentGrid::Box> boxes(m);
  std::vector<double> lengths(m);
  for (std::size_t j = 0; j < m; ++j) {
    f0[j] = cyclic ? other.arc(o0, j) / lo : (other.s[j] - other.s[o0]) / lo;
    f1[j] = f0[j] + dist(other.p[j], other.p[other.next(j)]) / lo;
    boxes[j] = arc_box(other, j);
    lengths[j] = dist(other.p[j], other.p[other.next(j)]);
  }
  std::nth_element(lengths.begin(), lengths.begin() + static_cast<std::ptrdiff_t>(m / 2), lengths.end());
  const SegmentGrid grid(std::move(boxes), std::max(lengths[m / 2], max_width / 8.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double fi = a.s[i] / la;
    double w = std::numeric_limits<double>::infinity();
    auto consider = [&](std::size_t j) {
      double df = std::abs(fi - f0[j]), df1 = std::abs(fi - f1[j]);
      if (cyclic) {
        df = std::min(df, 1.0 - df);
        df1 = std::min(df1, std::abs(1.0 - df1));
      }
      if (df > window_fraction && df1 > window_fraction) return;
      w = std::min(w, point_arc_distance(a.p[i], other.p[j], other.p[other.next(j)], other.seg_kappa[j]));
    };
    for (double r = grid.cell_size();; r = std::min(2.0 * r, max_width)) {
      grid.for_each_near(a.p[i], r, consider);
      if (w <= r || r >= max_width) break;
    }
    a.width[i] = w <= max_width ? w : std::numeric_limits<double>::infinity();
  }
}

/// Side of `other` as seen along `b` in its stored order: +1 when most of
/// b's segments have the nearest cone of `other` on their left.
inline int side_of(const Boundary& b, const Boundary& other) {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(other.n());
  for (const P2& q : other.p) pts.emplace_back(q.x, q.y);
  const KdTree2d tree(std::move(pts));
  int votes = 0;
  for (std::size_t i = 0; i + 1 < b.n() || (b.closed && i < b.n()); ++i) {
    const P2 a = b.p[i], c = b.p[b.next(i)];
    const P2 mid = 0.5 * (a + c);
    const P2 near = other.p[tree.nearest(Eigen::Vector2d(mid.x, mid.y))];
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

/// Largest distance between two of the points: the diameter of their convex
/// hull by rotating calipers for many points, all pairs for a few.
inline double max_pairwise_distance(std::vector<P2> pts) {
  const std::size_t n = pts.size();
  double best = 0.0;
  if (n <= 64) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) best = std::max(best, dist(pts[i], pts[j]));
    return best;
  }
  std::sort(pts.begin(), pts.end(), [](P2 a, P2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<P2> hull(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {  // Andrew's monotone chain
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = n - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  const std::size_t h = hull.size();
  if (h < 3) {
    for (std::size_t i = 0; i < h; ++i)
      for (std::size_t j = i + 1; j < h; ++j) best = std::max(best, dist(hull[i], hull[j]));
    return best;
  }
  for (std::size_t i = 0, j = 1; i < h; ++i) {
    const P2 e = hull[(i + 1) % h] - hull[i];
    while (cross(e, hull[(j + 1) % h] - hull[i]) > cross(e, hull[j] - hull[i])) j = (j + 1) % h;
    best = std::max({best, dist(hull[i], hull[j]), dist(hull[(i + 1) % h], hull[j])});
  }
  return best;
}

}  // namespace fsd::sim::detail
