// SPDX-License-Identifier: MIT
#pragma once
// Gate building for the gate-tree search (gate_tree.hpp): every pair of cones at a
// plausible lane width is a gate (gates.hpp), plus the flat cone tables the search reads
// in its innermost loop.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/planning/gate_tree_options.hpp"
#include "fsd/planning/gates.hpp"

namespace fsd::planning {

/// Fills `color` (colour probabilities per cone), `xy` (cone positions x0 y0 x1 y1 ...),
/// `gates` (every cone pair of width in [min_gate_width_m, max_gate_width_m]) and `mid`
/// (the gates' midpoints, same layout as xy). False when more than `max_gates` gates are
/// found.
inline bool build_gates(const GateTreeOptions& o, std::span<const Coned> cones, std::size_t max_gates,
                        std::vector<GateColorProbabilities>& color, std::vector<double>& xy,
                        std::vector<Gate>& gates, std::vector<double>& mid) noexcept {
  color.clear();
  xy.clear();
  mid.clear();
  for (const Coned& c : cones) {
    color.push_back(gate_color_probabilities(c));
    xy.push_back(c.position.x());
    xy.push_back(c.position.y());
  }
  const double wmin2 = o.min_gate_width_m * o.min_gate_width_m;
  const double wmax2 = o.max_gate_width_m * o.max_gate_width_m;
  for (std::size_t i = 0; i < cones.size(); ++i) {
    for (std::size_t j = i + 1; j < cones.size(); ++j) {
      const Eigen::Vector2d ab = cones[j].position - cones[i].position;
      const double d2 = ab.squaredNorm();
      if (d2 < wmin2 || d2 > wmax2) continue;
      if (gates.size() == max_gates) return false;
      Gate g;
      g.a = static_cast<std::uint32_t>(i);
      g.b = static_cast<std::uint32_t>(j);
      g.mid = 0.5 * (cones[i].position + cones[j].position);
      g.width_m = std::sqrt(d2);
      g.normal = Eigen::Vector2d(-ab.y(), ab.x()) / g.width_m;
      gates.push_back(g);
      mid.push_back(g.mid.x());
      mid.push_back(g.mid.y());
    }
  }
  return true;
}

/// Marks the narrow same-colour gates: two neighbours of one boundary, so passing
/// through one crosses that boundary. (Not used as crossing edges: a false positive in
/// the lane can be within same_color_edge_m of a cone on each side and would close the
/// lane.)
inline void mark_boundary_gates(const GateTreeOptions& o, std::span<const GateColorProbabilities> color,
                                std::span<Gate> gates) noexcept {
  if (o.weight_boundary_crossing <= 0.0) return;
  for (Gate& g : gates)
    g.boundary_edge = g.width_m <= o.same_color_edge_m && probably_same_side_colour(color[g.a], color[g.b]);
}

}  // namespace fsd::planning
