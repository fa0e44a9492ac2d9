// SPDX-License-Identifier: MIT
#pragma once
// Leaf selection of the gate-tree search, shared by the tree and the exhaustive search.
// A full path (depth D, or ending in a loop-closing node) scores its sum of gate costs. A
// dead end (a leaf at level l < D with no feasible gate) is one of two kinds:
//  * inside the view (cones ahead of it): it scores its sum plus (D - l) *
//    dead_end_level_cost, so it loses to any full path that is not much worse (e.g. one
//    that runs on past a false positive);
//  * at the edge of the view (no cone ahead): such dead ends all reach the end of what
//    is seen, so among them the lowest sum wins, whatever their number of gates (a detour
//    over a diagonal or same-side gate only adds a level). The winner then competes with
//    the full paths with (D - l) * view_end_level_cost added.
#include <cstddef>
#include <limits>

namespace fsd::planning {

/// The best leaf so far, and the best dead end at the edge of the view; `Payload` is what
/// the caller needs of the leaf (its first node or that node's index).
template <typename Payload>
struct LeafPick {
  double best = std::numeric_limits<double>::infinity();
  double end_sum = std::numeric_limits<double>::infinity();
  std::size_t end_level = 0;
  Payload best_payload{}, end_payload{};
  bool have_best = false, have_end = false;

  /// Offers a leaf at `level` with gate-cost sum `sum`; `full` for a full-depth or
  /// loop-closing leaf, `cones_ahead()` (asked for a dead end only) tells the two kinds
  /// of dead end apart.
  template <typename ConesAhead>
  void offer(std::size_t level, bool full, ConesAhead&& cones_ahead, double sum, const Payload& payload,
             std::size_t depth, double dead_end_level_cost) noexcept {
    double score = sum;
    if (!full) {
      if (!cones_ahead()) {
        if (sum < end_sum) {
          end_sum = sum;
          end_level = level;
          end_payload = payload;
          have_end = true;
        }
        return;
      }
      score += static_cast<double>(depth - level) * dead_end_level_cost;
    }
    if (score < best) {
      best = score;
      best_payload = payload;
      have_best = true;
    }
  }

  /// The winner into `out`; false when no leaf was offered.
  bool finish(std::size_t depth, double view_end_level_cost, Payload* out) const noexcept {
    if (have_end) {
      const double score = end_sum + static_cast<double>(depth - end_level) * view_end_level_cost;
      if (!have_best || score < best) {
        *out = end_payload;
        return true;
      }
    }
    if (!have_best) return false;
    *out = best_payload;
    return true;
  }
};

}  // namespace fsd::planning
