// SPDX-License-Identifier: MIT
#pragma once
// The cost terms of one step of the gate-tree search (gate_tree.hpp), from a node to a
// gate g, each a function of its own:
//   distance      w_d |v|                       a long step skips gates in between
//   width         w_w (width - nominal)^2       a lane keeps its width
//   heading       w_h dheading^2                a lane bends smoothly
//   passage       w_p passage^2                 the car passes a gate square to it
//   colour        E[table(colour L, colour R)]  blue left, yellow right
//   cone in lane  w_c (cones in the lane piece) the lane between two gates is free
//   cone near     w_s (cones near the step)     the car would run a cone over
//   crossing      w_b (boundary edges crossed)  a step across a row leaves the lane
// and the geometric counts behind the last three. Plain doubles throughout: these run in
// the innermost loop of the search (and Eigen is slow in Debug builds).
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fsd/planning/gate_tree_options.hpp"
#include "fsd/planning/gates.hpp"

namespace fsd::planning {

/// w_d |v|: the step length `d_m` from the node to the gate's midpoint.
inline double distance_cost(const GateTreeOptions& o, double d_m) noexcept { return o.weight_distance * d_m; }

/// w_w (width - nominal)^2: the gate's deviation from the nominal lane width.
inline double width_cost(const GateTreeOptions& o, double width_m) noexcept {
  const double dw = width_m - o.nominal_gate_width_m;
  return o.weight_width * dw * dw;
}

/// w_h dheading^2: the change `dh_rad` of the path heading at the node.
inline double heading_cost(const GateTreeOptions& o, double dh_rad) noexcept {
  return o.weight_heading * dh_rad * dh_rad;
}

/// w_p passage^2: the angle between the gate normal and the arrival tangent of a smooth
/// arc through the step (zero on straights and circles).
inline double passage_cost(const GateTreeOptions& o, double passage_rad) noexcept {
  return o.weight_passage * passage_rad * passage_rad;
}

/// Colour cost of a gate with left cone colour `l` and right cone colour `r` (GateColor
/// order: blue, yellow, orange, unknown): blue left and yellow right is correct, yellow
/// left and blue right is the inverted lane, two cones of one side's colour are one
/// boundary, orange stands on both sides, unknown says nothing.
inline double colour_table_cost(const GateTreeOptions& o, std::size_t l, std::size_t r) noexcept {
  const double ok = o.color_correct_cost, org = o.color_orange_cost, unc = o.color_uncertain_cost,
               same = o.color_same_cost, inv = o.color_inverted_cost;
  const double t[4][4] = {{same, ok, org, unc},
                          {inv, same, same, same},
                          {same, org, org, unc},
                          {same, unc, unc, unc}};
  return t[l][r];
}

/// The expected colour cost over the left (`pl`) and right (`pr`) cone colour
/// probabilities: sum_ij pl[i] pr[j] table(i, j).
inline double colour_cost(const GateTreeOptions& o, const GateColorProbabilities& pl,
                          const GateColorProbabilities& pr) noexcept {
  double colour = 0.0;
  for (std::size_t i = 0; i < kGateColorCount; ++i) {
    if (pl[i] == 0.0) continue;
    for (std::size_t j = 0; j < kGateColorCount; ++j) colour += pl[i] * pr[j] * colour_table_cost(o, i, j);
  }
  return colour;
}

/// w_c n: `n` cones inside the lane piece between the node's gate and the next.
inline double cone_in_lane_cost(const GateTreeOptions& o, double n) noexcept { return o.weight_cone_in_lane * n; }

/// w_s n: `n` cones within step_clearance_m of the step.
inline double cone_near_step_cost(const GateTreeOptions& o, double n) noexcept {
  return o.weight_cone_near_step * n;
}

/// w_b n: `n` boundary edges the step crosses.
inline double boundary_crossing_cost(const GateTreeOptions& o, double n) noexcept {
  return o.weight_boundary_crossing * n;
}

/// Do the segments a -> b and c -> d cross properly (each strictly separates the other's
/// ends)?
inline bool segments_cross(double ax, double ay, double bx, double by, double cx, double cy, double dx,
                           double dy) noexcept {
  auto cross = [](double ox, double oy, double ux, double uy, double vx, double vy) {
    return (ux - ox) * (vy - oy) - (uy - oy) * (vx - ox);
  };
  const double d1 = cross(ax, ay, bx, by, cx, cy), d2 = cross(ax, ay, bx, by, dx, dy);
  const double d3 = cross(cx, cy, dx, dy, ax, ay), d4 = cross(cx, cy, dx, dy, bx, by);
  return ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) &&
         ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0));
}
inline bool segments_cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                           const Eigen::Vector2d& d) noexcept {
  return segments_cross(a.x(), a.y(), b.x(), b.y(), c.x(), c.y(), d.x(), d.y());
}

/// Number of cones (other than the four corners) strictly inside the polygon
/// fl -> L -> R -> fr (even-odd rule), with a bounding-box pre-check; `xy` holds the cone
/// positions as x0 y0 x1 y1 ...
inline double count_cones_inside(std::span<const double> xy, std::uint32_t fl, std::uint32_t L, std::uint32_t R,
                                 std::uint32_t fr) noexcept {
  const std::uint32_t id[4] = {fl, L, R, fr};
  double qx[4], qy[4];
  for (int k = 0; k < 4; ++k) {
    qx[k] = xy[2 * id[k]];
    qy[k] = xy[2 * id[k] + 1];
  }
  const double lox = std::min(std::min(qx[0], qx[1]), std::min(qx[2], qx[3]));
  const double hix = std::max(std::max(qx[0], qx[1]), std::max(qx[2], qx[3]));
  const double loy = std::min(std::min(qy[0], qy[1]), std::min(qy[2], qy[3]));
  const double hiy = std::max(std::max(qy[0], qy[1]), std::max(qy[2], qy[3]));
  int n = 0;
  const std::size_t nc = xy.size() / 2;
  const double* p = xy.data();
  for (std::size_t i = 0; i < nc; ++i) {
    const double px = p[2 * i], py = p[2 * i + 1];
    if (px <= lox || px >= hix || py <= loy || py >= hiy) continue;
    if (i == fl || i == L || i == R || i == fr) continue;
    bool in = false;
    for (int a = 0, b = 3; a < 4; b = a++) {
      if ((qy[a] > py) != (qy[b] > py) && px < (qx[b] - qx[a]) * (py - qy[a]) / (qy[b] - qy[a]) + qx[a])
        in = !in;
    }
    n += in;
  }
  return static_cast<double>(n);
}

/// Number of cones closer than `clearance_m` to the segment (ax, ay) -> (bx, by), other
/// than the cones L and R of the gate reached and fl and fr of the gate left (-1: none).
inline double count_cones_near_step(std::span<const double> xy, double ax, double ay, double bx, double by,
                                    double clearance_m, std::int32_t fl, std::int32_t fr, std::uint32_t L,
                                    std::uint32_t R) noexcept {
  const double clr = clearance_m;
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  const double lox = std::min(ax, bx) - clr, hix = std::max(ax, bx) + clr;
  const double loy = std::min(ay, by) - clr, hiy = std::max(ay, by) + clr;
  const std::size_t nc = xy.size() / 2;
  int n = 0;
  for (std::size_t i = 0; i < nc; ++i) {
    const double px = xy[2 * i], py = xy[2 * i + 1];
    if (px < lox || px > hix || py < loy || py > hiy) continue;
    const auto si = static_cast<std::int32_t>(i);
    if (i == L || i == R || si == fl || si == fr) continue;
    double u = ((px - ax) * dx + (py - ay) * dy) / len2;
    u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
    const double ex = ax + u * dx - px, ey = ay + u * dy - py;
    n += ex * ex + ey * ey < clr * clr;
  }
  return static_cast<double>(n);
}

}  // namespace fsd::planning
