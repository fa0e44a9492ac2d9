// SPDX-License-Identifier: MIT
#pragma once
// Options of the gate-tree centerline search (gate_tree.hpp): the gate limits, the cost
// weights of every term (gate_costs.hpp), the boundary edges (boundary_edges.hpp), the
// selection rule and the loop closure, and the buffer sizes fixed at create().
#include <cmath>
#include <cstddef>
#include <string>

#include "fsd/core/angle.hpp"
#include "fsd/planning/one_boundary_path.hpp"

namespace fsd::planning {

struct GateTreeOptions {
  double search_radius_m = 8.0;        ///< gates costed around each node (paper: 8 m)
  std::size_t branching = 3;           ///< cheapest gates kept per node (paper: 3), 1..4
  std::size_t depth = 3;               ///< tree depth (paper: 3), 1..4
  double min_step_m = 1.0;             ///< gates closer than this to a node are ignored
  double min_gate_width_m = 2.6;       ///< narrower cone pairs are no gate (lanes are >= 3 m)
  double max_gate_width_m = 6.5;       ///< wider cone pairs are no gate
  double nominal_gate_width_m = 3.5;   ///< width with zero width cost
  double max_heading_change_rad = deg_to_rad(80.0);  ///< sharper turns are rejected
  double max_passage_angle_rad = deg_to_rad(70.0);   ///< more oblique passages are rejected
  /// Steps leaving a gate more obliquely than this (against its normal) are rejected;
  /// pi/2 disables the test. Tuned on the local-view and detector figures (docs/planning.md).
  double max_departure_angle_rad = deg_to_rad(60.0);
  double weight_distance = 0.3;        ///< cost per metre to the previous gate
  double weight_width = 1.0;           ///< cost per m^2 of width deviation
  double weight_heading = 6.0;         ///< cost per rad^2 of heading change
  double weight_passage = 5.0;         ///< cost per rad^2 of passage angle
  double color_correct_cost = 0.0;     ///< blue left, yellow right
  double color_orange_cost = 0.2;      ///< an orange cone with a correct or orange partner
  double color_uncertain_cost = 1.0;   ///< a cone of unknown colour
  double color_same_cost = 8.0;        ///< both cones the same colour, or one on the wrong side
  double color_inverted_cost = 30.0;   ///< yellow left and blue right
  double weight_cone_in_lane = 3.0;    ///< cost per cone inside the lane piece between two gates
  double weight_cone_near_step = 9.0;  ///< cost per cone within step_clearance_m of a step
  double step_clearance_m = 0.7;       ///< a step this close to a cone would touch it (half a car)
  /// Boundary edges: two cones closer than `boundary_edge_m` (any colours; shorter than
  /// any gate, so they cannot be the two sides of the lane) are neighbours in one row of
  /// cones, unless neither cone has another such edge (a lone pair: usually a false
  /// positive next to a real cone). A step (car -> first gate, or gate -> gate) that
  /// crosses a boundary edge jumps across a row into another lane, and a gate of two
  /// probably-same-colour cones (blue or yellow, probability >= 0.5 each) at most
  /// `same_color_edge_m` wide is two neighbours of one boundary; each costs
  /// `weight_boundary_crossing` (above max_gate_cost: rejected). 0 disables either.
  /// Two probably-same-colour cones closer than `same_color_row_edge_m` are a boundary
  /// edge too (a colour is more evidence of a row than a distance; EUFS comp_2021's rows
  /// have 1.7-2 m gaps; 0 off).
  double boundary_edge_m = 1.9;
  double same_color_row_edge_m = 2.0;
  double same_color_edge_m = 3.0;
  double weight_boundary_crossing = 25.0;
  double max_gate_cost = 20.0;         ///< costlier gates are rejected (ends the path)
  /// A dead end (a branch with no feasible gate before depth D) competes with the full
  /// paths as if each level it could not fill cost this much: `dead_end_level_cost` when
  /// cones lie ahead of it (it stopped inside the view, e.g. at a false positive),
  /// `view_end_level_cost` when none do (it reached the edge of the view). A huge value
  /// makes a full path always win, and the search then adds a same-side or diagonal gate
  /// at the end of a view just to reach depth D (zig-zags in colour-blind local views).
  double dead_end_level_cost = 17.0;
  double view_end_level_cost = 15.0;
  double close_radius_m = 2.0;         ///< a gate this close to the start closes the loop
  double min_loop_length_m = 40.0;     ///< the loop may close only after this path length
  std::size_t closing_gates = 3;       ///< reaching one of the first N gates also closes it
  std::size_t min_path_gates = 3;      ///< shorter results are reported as too_short
  std::size_t max_path_gates = 1000;   ///< the search stops after this many gates
  /// When the gate search finds no path of min_path_gates, or only one whose every gate
  /// has two cones of one side's colour (a walk along one row), or one that crosses the
  /// tight row (cones closer than any gate is wide) beside the car, follow the one visible
  /// boundary instead (see one_boundary_path.hpp; SearchOutcome::one_boundary).
  bool one_boundary_fallback = true;
  OneBoundaryOptions one_boundary{};

  bool valid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
    if (!pos(search_radius_m)) return fail("search_radius_m must be finite and > 0");
    if (branching < 1 || branching > 4) return fail("branching must be in [1, 4]");
    if (depth < 1 || depth > 4) return fail("depth must be in [1, 4]");
    if (!nonneg(min_step_m) || min_step_m >= search_radius_m)
      return fail("min_step_m must be >= 0 and < search_radius_m");
    if (!pos(min_gate_width_m) || !pos(max_gate_width_m) || min_gate_width_m > max_gate_width_m)
      return fail("gate widths must be > 0 with min_gate_width_m <= max_gate_width_m");
    if (!pos(nominal_gate_width_m)) return fail("nominal_gate_width_m must be > 0");
    if (!pos(max_heading_change_rad) || max_heading_change_rad > pi_v<double>)
      return fail("max_heading_change_rad must be in (0, pi]");
    if (!pos(max_passage_angle_rad) || max_passage_angle_rad > pi_v<double> / 2.0)
      return fail("max_passage_angle_rad must be in (0, pi/2]");
    if (!pos(max_departure_angle_rad) || max_departure_angle_rad > pi_v<double> / 2.0)
      return fail("max_departure_angle_rad must be in (0, pi/2]");
    for (double w : {weight_distance, weight_width, weight_heading, weight_passage,
                     color_correct_cost, color_orange_cost, color_uncertain_cost,
                     color_same_cost, color_inverted_cost, weight_cone_in_lane, max_gate_cost,
                     dead_end_level_cost, view_end_level_cost, weight_cone_near_step,
                     step_clearance_m, boundary_edge_m, same_color_edge_m, same_color_row_edge_m,
                     weight_boundary_crossing})
      if (!nonneg(w)) return fail("weights and colour costs must be finite and >= 0");
    if (boundary_edge_m >= min_gate_width_m || same_color_row_edge_m >= min_gate_width_m)
      return fail("boundary_edge_m and same_color_row_edge_m must be < min_gate_width_m (an edge is never a gate)");
    if (!nonneg(close_radius_m)) return fail("close_radius_m must be >= 0");
    if (!nonneg(min_loop_length_m)) return fail("min_loop_length_m must be >= 0");
    if (max_path_gates < 1) return fail("max_path_gates must be >= 1");
    if (one_boundary.tight_row_spacing_m > min_gate_width_m)
      return fail("one_boundary.tight_row_spacing_m must be <= min_gate_width_m (a row's step is never a gate)");
    return one_boundary.valid(why);
  }
};

/// Buffer sizes fixed at create(); a search that needs more reports capacity_exceeded.
struct GateTreeCapacity {
  std::size_t max_cones = 512;
  std::size_t max_gates = 16384;
  std::size_t max_cells = 4096;  ///< spatial grid cells (the cell grows when exceeded)
  std::size_t max_edges = 16384;  ///< boundary edges (short cone pairs, see GateTreeOptions)
};

}  // namespace fsd::planning
