// SPDX-License-Identifier: MIT
#pragma once
// A closed path made of straights and circular arcs (a polygon with rounded
// corners), its offset curves and cone placement along them. Used by the track
// generator and the standard layouts, and by tests to build exact layouts.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/detail/track_geometry.hpp"

namespace fsd::sim::detail {

/// A straight (kappa == 0) or a circular arc (signed kappa, > 0 turns left).
struct PathPiece {
  P2 start;
  double heading_rad = 0.0;
  double length_m = 0.0;
  double kappa = 0.0;

  double heading_at(double u) const noexcept { return heading_rad + kappa * u; }
  /// Point at arc length u along the piece, shifted `lateral` to the left.
  P2 point_at(double u, double lateral = 0.0) const noexcept {
    P2 p;
    if (std::abs(kappa) < 1e-12) {
      p = start + u * P2{std::cos(heading_rad), std::sin(heading_rad)};
    } else {
      const double h1 = heading_rad + kappa * u;
      p = start + P2{(std::sin(h1) - std::sin(heading_rad)) / kappa,
                     -(std::cos(h1) - std::cos(heading_rad)) / kappa};
    }
    const double h = heading_at(u);
    return p + lateral * P2{-std::sin(h), std::cos(h)};
  }
  P2 end_point() const noexcept { return point_at(length_m); }
  /// Length of the curve offset `lateral` to the left (arcs shrink on the inside).
  double offset_length(double lateral) const noexcept {
    return length_m * std::max(0.0, 1.0 - kappa * lateral);
  }
};

struct RoundedPath {
  std::vector<PathPiece> pieces;
  double length() const noexcept {
    double l = 0.0;
    for (const auto& p : pieces) l += p.length_m;
    return l;
  }
  /// Point (and heading) at arc length s from the start (wraps on closed paths).
  P2 point_at(double s, double lateral = 0.0, double* heading = nullptr) const noexcept {
    const double total = length();
    if (total > 0.0) {
      s = std::fmod(s, total);
      if (s < 0.0) s += total;
    }
    for (const auto& p : pieces) {
      if (s <= p.length_m || &p == &pieces.back()) {
        const double u = std::min(s, p.length_m);
        if (heading) *heading = p.heading_at(u);
        return p.point_at(u, lateral);
      }
      s -= p.length_m;
    }
    return {};
  }
};

/// Rounded polygon: each vertex of the closed polygon `v` becomes an arc of
/// radius `radius[i]` tangent to both edges. Returns nullopt when two arcs do
/// not fit on an edge (a negative straight) or a vertex turns by ~180 degrees.
/// The path starts at the end of the arc of vertex 0.
inline std::optional<RoundedPath> make_rounded_polygon(const std::vector<P2>& v,
                                                       const std::vector<double>& radius) {
  const std::size_t n = v.size();
  if (n < 3 || radius.size() != n) return std::nullopt;
  std::vector<double> phi(n), tangent(n);
  std::vector<P2> dir(n);  // direction of edge i -> i+1
  for (std::size_t i = 0; i < n; ++i) {
    const P2 e = v[(i + 1) % n] - v[i];
    const double l = norm(e);
    if (l <= 0.0) return std::nullopt;
    dir[i] = (1.0 / l) * e;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const P2 din = dir[(i + n - 1) % n], dout = dir[i];
    phi[i] = std::atan2(cross(din, dout), dot(din, dout));
    if (std::abs(phi[i]) > std::numbers::pi - 1e-3) return std::nullopt;
    tangent[i] = radius[i] * std::tan(0.5 * std::abs(phi[i]));
  }
  RoundedPath path;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = k, j = (k + 1) % n;
    const double edge = dist(v[i], v[j]);
    const double straight = edge - tangent[i] - tangent[j];
    if (straight < 0.0) return std::nullopt;
    const double h = std::atan2(dir[i].y, dir[i].x);
    PathPiece s;
    s.start = v[i] + tangent[i] * dir[i];
    s.heading_rad = h;
    s.length_m = straight;
    path.pieces.push_back(s);
    PathPiece a;
    a.start = v[j] - tangent[j] * dir[i];
    a.heading_rad = h;
    a.length_m = radius[j] * std::abs(phi[j]);
    a.kappa = (phi[j] > 0.0 ? 1.0 : -1.0) / radius[j];
    path.pieces.push_back(a);
  }
  return path;
}

/// Cones along the curve offset `lateral` to the left of the path: the ends of
/// every piece plus evenly spaced cones inside it (spacing <= straight_spacing
/// on straights, <= turn_spacing on arcs). Cones closer than min_spacing to the
/// previous one are dropped. `closed`: the path end is its start.
inline std::vector<P2> place_cones(const RoundedPath& path, double lateral,
                                   double straight_spacing, double turn_spacing,
                                   double min_spacing, bool closed) {
  std::vector<P2> out;
  for (const auto& piece : path.pieces) {
    const double lo = piece.offset_length(lateral);
    const double spacing = std::abs(piece.kappa) < 1e-12 ? straight_spacing : turn_spacing;
    const auto m = static_cast<std::size_t>(std::max(1.0, std::ceil(lo / spacing - 1e-9)));
    for (std::size_t k = 0; k < m; ++k) {
      const double u = piece.length_m * static_cast<double>(k) / static_cast<double>(m);
      const P2 p = piece.point_at(u, lateral);
      if (!out.empty() && dist(out.back(), p) < min_spacing) continue;
      out.push_back(p);
    }
  }
  if (!closed && !path.pieces.empty()) {
    const P2 p = path.pieces.back().point_at(path.pieces.back().length_m, lateral);
    if (out.empty() || dist(out.back(), p) >= min_spacing) out.push_back(p);
  }
  if (closed && out.size() > 1 && dist(out.back(), out.front()) < min_spacing) out.pop_back();
  return out;
}

inline Coned make_cone(P2 p, ConeColor color) {
  Coned c;
  c.position = Eigen::Vector2d(p.x, p.y);
  c.color = color;
  return c;
}

/// Centerline samples every `spacing` metres (closed: the end is not repeated).
inline std::vector<CenterlinePoint> sample_centerline(const RoundedPath& path, double spacing,
                                                      double width_left, double width_right,
                                                      bool closed) {
  std::vector<CenterlinePoint> out;
  const double total = path.length();
  const auto n = static_cast<std::size_t>(std::max(1.0, std::round(total / spacing)));
  const std::size_t count = closed ? n : n + 1;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double s = total * static_cast<double>(i) / static_cast<double>(n);
    const P2 p = closed ? path.point_at(s) : (i == n ? path.pieces.back().end_point()
                                                      : path.point_at(s));
    out.push_back({p.x, p.y, width_left, width_right});
  }
  return out;
}

}  // namespace fsd::sim::detail
