// SPDX-License-Identifier: MIT
#pragma once
// The track's two cone lines along a gate path: every gate the path passes through has
// one cone on each side of the path's direction, so walking the path lists each boundary
// in driving order. Only cones the path drove between are listed: cones lying around
// outside the lane, which the search never made a gate of, are not part of the edge.
#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/planning/gate_tree_result.hpp"
#include "fsd/planning/gates.hpp"

namespace fsd::planning {

struct GatePathBoundaries {
  std::vector<Eigen::Vector2d> left;   ///< cones left of the driving direction, in driving order
  std::vector<Eigen::Vector2d> right;  ///< cones right of it
};

/// The cone lines of `path` (a search result's path, with `gates` and `cones` of the same
/// search): for each gate point, its cone left of the path's direction there (the chord
/// from the previous to the next point) goes to `left`, the other to `right`, each cone
/// once, the first time the path uses it. Points that are not gates (the start pose, a
/// one-boundary path) add nothing. Allocates.
inline GatePathBoundaries gate_path_boundaries(std::span<const PathPoint> path, std::span<const Gate> gates,
                                               std::span<const Coned> cones) {
  GatePathBoundaries out;
  std::vector<bool> listed(cones.size(), false);
  auto add = [&](std::uint32_t cone, std::vector<Eigen::Vector2d>& line) {
    if (cone >= cones.size() || listed[cone]) return;
    listed[cone] = true;
    line.push_back(cones[cone].position);
  };
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::int32_t g = path[i].gate;
    if (g < 0 || static_cast<std::size_t>(g) >= gates.size()) continue;
    const Eigen::Vector2d before = path[i == 0 ? 0 : i - 1].position;
    const Eigen::Vector2d after = path[i + 1 < path.size() ? i + 1 : i].position;
    const Eigen::Vector2d dir = after - before;
    const Gate& gate = gates[static_cast<std::size_t>(g)];
    if (gate.a >= cones.size() || gate.b >= cones.size()) continue;
    const Eigen::Vector2d to_a = cones[gate.a].position - gate.mid;
    const bool a_is_left = dir.x() * to_a.y() - dir.y() * to_a.x() > 0.0;
    add(a_is_left ? gate.a : gate.b, out.left);
    add(a_is_left ? gate.b : gate.a, out.right);
  }
  return out;
}

}  // namespace fsd::planning
