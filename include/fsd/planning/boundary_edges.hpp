// SPDX-License-Identifier: MIT
#pragma once
// Boundary edges of the gate-tree search (GateTreeOptions::boundary_edge_m): two cones
// closer than any gate is wide cannot be the two sides of the lane, so they are
// neighbours in one row of cones, and a step of the path that crosses the segment between
// them jumps across that row into another lane.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fsd/planning/gate_tree_options.hpp"
#include "fsd/planning/gates.hpp"

namespace fsd::planning {

/// Two neighbouring cones of one row, with the bounding box of their segment.
struct BoundaryEdge {
  std::uint32_t a = 0, b = 0;
  double lox = 0.0, hix = 0.0, loy = 0.0, hiy = 0.0;
};

/// The boundary edges among the cones at `xy` (x0 y0 x1 y1 ...) with colours `color`:
/// pairs closer than boundary_edge_m, or probably-same-colour pairs closer than
/// same_color_row_edge_m, without the lone pairs (neither cone has another edge). None
/// when weight_boundary_crossing is 0. False when more than `max_edges` are found.
/// `degree` is scratch (edges per cone).
inline bool build_boundary_edges(const GateTreeOptions& o, std::span<const double> xy,
                                 std::span<const GateColorProbabilities> color, std::size_t max_edges,
                                 std::vector<BoundaryEdge>& edges, std::vector<std::uint32_t>& degree) noexcept {
  edges.clear();
  const bool any = o.weight_boundary_crossing > 0.0;
  const double e2 = o.boundary_edge_m * o.boundary_edge_m;
  const double row2 = o.same_color_row_edge_m * o.same_color_row_edge_m;
  const std::size_t nc = color.size();
  for (std::size_t i = 0; any && i < nc; ++i) {
    const double xi = xy[2 * i], yi = xy[2 * i + 1];
    for (std::size_t j = i + 1; j < nc; ++j) {
      const double dx = xy[2 * j] - xi, dy = xy[2 * j + 1] - yi;
      const double d2 = dx * dx + dy * dy;
      if (d2 >= e2 && !(d2 < row2 && probably_same_side_colour(color[i], color[j]))) continue;
      if (edges.size() == max_edges) return false;
      BoundaryEdge e;
      e.a = static_cast<std::uint32_t>(i);
      e.b = static_cast<std::uint32_t>(j);
      e.lox = std::min(xi, xi + dx);
      e.hix = std::max(xi, xi + dx);
      e.loy = std::min(yi, yi + dy);
      e.hiy = std::max(yi, yi + dy);
      edges.push_back(e);
    }
  }
  // A lone pair (neither cone has another edge) is no row of cones: typically a false
  // positive or a swapped colour next to a real cone, which must not block the lane.
  degree.assign(nc, 0);
  for (const BoundaryEdge& e : edges) {
    ++degree[e.a];
    ++degree[e.b];
  }
  std::size_t kept = 0;
  for (const BoundaryEdge& e : edges)
    if (degree[e.a] > 1 || degree[e.b] > 1) edges[kept++] = e;
  edges.resize(kept);
  return true;
}

/// Number of boundary edges the step (ax, ay) -> (bx, by) crosses, other than the two
/// gates' own cone pairs (L, R reached, fl, fr left; never edges while boundary_edge_m <
/// min_gate_width_m, which GateTreeOptions::valid() enforces; kept as a guard).
inline double count_boundary_crossings(std::span<const BoundaryEdge> edges, std::span<const double> xy, double ax,
                                       double ay, double bx, double by, std::int32_t fl, std::int32_t fr,
                                       std::uint32_t L, std::uint32_t R) noexcept {
  const double lox = std::min(ax, bx), hix = std::max(ax, bx);
  const double loy = std::min(ay, by), hiy = std::max(ay, by);
  const double dx = bx - ax, dy = by - ay;
  const double* p = xy.data();
  int n = 0;
  for (const BoundaryEdge& e : edges) {
    if (e.hix < lox || e.lox > hix || e.hiy < loy || e.loy > hiy) continue;
    const double px = p[2 * e.a], py = p[2 * e.a + 1], qx = p[2 * e.b], qy = p[2 * e.b + 1];
    const double d1 = dx * (py - ay) - dy * (px - ax);
    const double d2 = dx * (qy - ay) - dy * (qx - ax);
    // Half-open sides (a point on the line counts as the negative side): a step through
    // a cone crosses exactly one of two edges that meet there on opposite sides, and
    // slipping exactly through a cone of a row is not a loophole.
    if ((d1 > 0.0) == (d2 > 0.0)) continue;
    const double ex = qx - px, ey = qy - py;
    const double d3 = ex * (ay - py) - ey * (ax - px);
    const double d4 = ex * (by - py) - ey * (bx - px);
    if ((d3 > 0.0) == (d4 > 0.0)) continue;
    const auto a = static_cast<std::int32_t>(e.a), b = static_cast<std::int32_t>(e.b);
    const bool own = ((e.a == L && e.b == R) || (e.a == R && e.b == L)) || ((a == fl && b == fr) || (a == fr && b == fl));
    n += !own;
  }
  return static_cast<double>(n);
}

}  // namespace fsd::planning
