// SPDX-License-Identifier: MIT
#pragma once
// Gate-tree centerline search (paper, "Detection of Track Centerline").
//
// From the car's pose every gate within `search_radius_m` is costed; the cheapest
// `branching` become nodes and are expanded the same way up to `depth` levels (3 x 3 by
// default). The first node of the cheapest full-depth path is committed to the centerline,
// the other first-level branches are dropped, the kept subtree moves up one level and its
// leaves are expanded to restore the depth. This repeats until the loop closes at the
// start, no gate is left (end of a local view) or `max_path_gates` is reached.
//
// Cost of a gate g reached from node n (n's heading is the direction from its parent, so
// a cost depends on the previous two gates only):
//   w_d |v| + w_w (width - nominal)^2 + w_h dheading^2 + w_p passage^2 + colour(L, R)
//   + w_c (cones inside the lane piece between n's gate and g)
//   + w_s (cones within step_clearance_m of the step n -> g, other than the gates' own)
//   + w_b (boundary edges the step crosses, + 1 when g is a narrow same-colour gate)
// with v = g.mid - n.pos, dheading = angle(v) - n.heading, passage = angle between the
// gate normal and angle(v) + dheading / 2 (the arrival tangent of a smooth arc: zero on
// straights and circles), and colour the expected cost over the left/right cone colour
// probabilities (near zero for blue|yellow, medium for uncertain, high for equal colours,
// very high for inverted). Hard limits: range (min_step_m, search_radius_m], heading
// change, passage angle, departure angle (the step against n's own gate normal),
// max_gate_cost; a cone may not change sides between consecutive gates and the two
// boundary edges between them may not cross.
//
// Selection: the lowest score over the tree's leaves: a full-depth path (a loop-closing
// node counts as full) scores its sum of gate costs; a dead end at level l inside the view
// its sum plus (depth - l) * dead_end_level_cost; the dead ends at the edge of the view (no
// cone ahead) are ranked by their sum alone and the best one competes with its sum plus
// (depth - l) * view_end_level_cost (see LeafPick).
//
// All buffers are sized by create(); search() is noexcept and allocates nothing.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "fsd/core/angle.hpp"
#include "fsd/core/cone.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/planning/gates.hpp"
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

enum class SearchOutcome : unsigned char {
  closed_loop,        ///< reached the start again: a full lap
  end_of_gates,       ///< no gate left ahead (normal end of a local view or open track)
  max_gates,          ///< stopped at max_path_gates
  too_short,          ///< fewer than min_path_gates gates found
  no_gate_found,      ///< no gate ahead of the start pose at all
  invalid_input,      ///< non-finite cone or pose
  capacity_exceeded,  ///< more cones or gates than reserved
  one_boundary,       ///< no gate path: the path follows the one visible boundary
};

constexpr std::string_view to_string(SearchOutcome o) noexcept {
  switch (o) {
    case SearchOutcome::closed_loop: return "closed_loop";
    case SearchOutcome::end_of_gates: return "end_of_gates";
    case SearchOutcome::max_gates: return "max_gates";
    case SearchOutcome::too_short: return "too_short";
    case SearchOutcome::no_gate_found: return "no_gate_found";
    case SearchOutcome::invalid_input: return "invalid_input";
    case SearchOutcome::capacity_exceeded: return "capacity_exceeded";
    case SearchOutcome::one_boundary: return "one_boundary";
  }
  return "invalid";
}

inline constexpr std::int32_t kStartPoint = -1;        ///< PathPoint::gate of the start pose
inline constexpr std::int32_t kOneBoundaryPoint = -2;  ///< PathPoint::gate of a one-boundary point

struct PathPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::int32_t gate = -1;  ///< index into gates(); kStartPoint or kOneBoundaryPoint otherwise
  double cost = 0.0;       ///< cost of reaching this gate
};

struct SearchResult {
  SearchOutcome outcome = SearchOutcome::no_gate_found;
  const char* message = "";            ///< why the search stopped (static text)
  std::span<const PathPoint> path;     ///< start pose first; points into the planner: valid until its next search, and only while it lives
  double total_cost = 0.0;
  double length_m = 0.0;               ///< polyline length of path
  std::size_t bad_index = static_cast<std::size_t>(-1);  ///< offending cone, if any
  std::size_t gate_count() const noexcept { return path.empty() ? 0 : path.size() - 1; }
  /// A usable path: a gate path, or a one-boundary path (check `outcome` to tell them apart).
  bool ok() const noexcept {
    return outcome == SearchOutcome::closed_loop || outcome == SearchOutcome::end_of_gates ||
           outcome == SearchOutcome::max_gates || outcome == SearchOutcome::one_boundary;
  }
  bool closed() const noexcept { return outcome == SearchOutcome::closed_loop; }
  /// A Status for callers outside the hot path (allocates the message).
  Status status() const {
    if (ok()) return Status::ok_status();
    const StatusCode c = outcome == SearchOutcome::invalid_input ? StatusCode::invalid_argument
                         : outcome == SearchOutcome::capacity_exceeded ? StatusCode::out_of_range
                                                                       : StatusCode::not_found;
    return Status(c, std::string(to_string(outcome)) + ": " + message);
  }
};

class GateTreePlanner {
 public:
  static Expected<GateTreePlanner> create(const GateTreeOptions& options = {},
                                          const GateTreeCapacity& capacity = {}) {
    std::string why;
    if (!options.valid(&why)) return Status(StatusCode::invalid_argument, why);
    if (capacity.max_cones < 2 || capacity.max_gates < 1 || capacity.max_cells < 1)
      return Status(StatusCode::invalid_argument, "capacity must allow >= 2 cones, 1 gate, 1 cell");
    GateTreePlanner p;
    p.opt_ = options;
    p.cap_ = capacity;
    // Exactly 0 at pi/2 (cos gives 6e-17), so "disabled" rejects nothing.
    p.cos_max_departure_ = options.max_departure_angle_rad >= pi_v<double> / 2.0
                               ? 0.0
                               : std::cos(options.max_departure_angle_rad);
    p.color_.reserve(capacity.max_cones);
    p.xy_.reserve(2 * capacity.max_cones);
    p.mid_.reserve(2 * capacity.max_gates);
    p.gates_.reserve(capacity.max_gates);
    p.edges_.reserve(capacity.max_edges);
    p.degree_.reserve(capacity.max_cones);
    p.used_.reserve(capacity.max_gates);
    p.cell_of_.reserve(capacity.max_gates);
    p.cell_gates_.reserve(capacity.max_gates);
    p.cell_start_.reserve(capacity.max_cells + 1);
    p.path_.reserve(std::max(options.max_path_gates, options.one_boundary.max_cones) + 1);
    p.one_boundary_ = OneBoundaryPath::create(options.one_boundary, capacity.max_cones).value();  // valid above
    std::size_t total = 0, width = 1;
    for (std::size_t l = 0; l <= options.depth; ++l) {
      p.level_offset_[l] = total;
      total += width;
      width *= options.branching;
    }
    p.tree_.assign(total, Node{});
    return p;
  }

  const GateTreeOptions& options() const noexcept { return opt_; }
  /// Gates built by the last search (indices as in PathPoint::gate).
  std::span<const Gate> gates() const noexcept { return gates_; }

  /// The paper's search: tree of depth x branching, commit one node at a time.
  SearchResult search(std::span<const Coned> cones, const Pose2d& start) noexcept {
    return run(cones, start, false);
  }
  /// Baseline: exhaustive search of the same depth over every feasible gate (not only the
  /// cheapest `branching`), recomputed from scratch at each step. Same costs and limits.
  SearchResult search_exhaustive(std::span<const Coned> cones, const Pose2d& start) noexcept {
    return run(cones, start, true);
  }

 private:
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  struct Node {
    std::int32_t gate = -1;  // -1: empty slot
    bool closing = false;
    double cost = 0.0;
    double x = 0.0, y = 0.0;  // position
    double heading = 0.0;
    std::int32_t left = -1, right = -1;  // the gate's cones by side (-1 for the start)
  };

  GateTreePlanner() = default;

  Node& at(std::size_t level, std::size_t k) noexcept { return tree_[level_offset_[level] + k]; }
  const Node& at(std::size_t level, std::size_t k) const noexcept {
    return tree_[level_offset_[level] + k];
  }
  std::size_t pow_b(std::size_t l) const noexcept {
    std::size_t w = 1;
    for (std::size_t i = 0; i < l; ++i) w *= opt_.branching;
    return w;
  }

  SearchResult fail(SearchOutcome o, const char* msg, std::size_t bad = static_cast<std::size_t>(-1)) noexcept {
    SearchResult r;
    r.outcome = o;
    r.message = msg;
    r.bad_index = bad;
    r.path = std::span<const PathPoint>(path_.data(), path_.size());
    return r;
  }

  SearchResult run(std::span<const Coned> cones, const Pose2d& start, bool exhaustive) noexcept {
    path_.clear();
    gates_.clear();
    if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw))
      return fail(SearchOutcome::invalid_input, "the start pose is not finite");
    if (cones.size() > cap_.max_cones)
      return fail(SearchOutcome::capacity_exceeded, "more cones than GateTreeCapacity::max_cones");
    for (std::size_t i = 0; i < cones.size(); ++i)
      if (!cones[i].position.allFinite())
        return fail(SearchOutcome::invalid_input, "a cone position is not finite (see bad_index)", i);
    if (cones.size() < 2) return fail(SearchOutcome::no_gate_found, "fewer than two cones");
    cones_ = cones;
    if (!build_gates()) return fail(SearchOutcome::capacity_exceeded, "more gates than GateTreeCapacity::max_gates");
    if (!build_edges()) return fail(SearchOutcome::capacity_exceeded, "more boundary edges than GateTreeCapacity::max_edges");
    mark_boundary_gates();
    build_grid(start);
    used_.assign(gates_.size(), 0);

    root_ = Node{};
    root_.x = start.x;
    root_.y = start.y;
    root_.heading = start.yaw;
    path_.push_back(PathPoint{Eigen::Vector2d(start.x, start.y), kStartPoint, 0.0});
    length_m_ = 0.0;
    double total = 0.0;
    SearchOutcome outcome = SearchOutcome::end_of_gates;
    const char* msg = "no gate left ahead of the path";

    if (!exhaustive) initial_tree();
    while (true) {
      if (path_.size() > opt_.max_path_gates) {
        outcome = SearchOutcome::max_gates;
        msg = "stopped at max_path_gates";
        break;
      }
      Node next;
      std::size_t first = 0;
      if (!(exhaustive ? step_exhaustive(&next) : select_tree(&next, &first))) break;
      path_.push_back(PathPoint{Eigen::Vector2d(next.x, next.y), next.gate, next.cost});
      length_m_ += std::hypot(next.x - root_.x, next.y - root_.y);
      total += next.cost;
      used_[static_cast<std::size_t>(next.gate)] = 1;
      root_ = next;
      if (next.closing) {
        outcome = SearchOutcome::closed_loop;
        msg = "the path reached the start again";
        break;
      }
      if (!exhaustive) shift_and_regrow(first);
    }
    const std::size_t n_gates = path_.size() - 1;
    if (n_gates == 0) {
      outcome = SearchOutcome::no_gate_found;
      msg = "no gate within search_radius_m ahead of the start pose";
    } else if (n_gates < opt_.min_path_gates && outcome != SearchOutcome::closed_loop) {
      outcome = SearchOutcome::too_short;
      msg = "fewer than min_path_gates gates found";
    }
    if (opt_.one_boundary_fallback && outcome != SearchOutcome::closed_loop)
      follow_one_boundary(start, &outcome, &msg, &total);
    SearchResult r;
    r.outcome = outcome;
    r.message = msg;
    r.path = std::span<const PathPoint>(path_.data(), path_.size());
    r.total_cost = total;
    r.length_m = length_m_;
    return r;
  }

  // Replaces the gate path by the one-boundary path when there is one and the gate search
  //   * found no path of min_path_gates, or
  //   * found one whose every gate is two cones of one side's colour (a walk along a row),
  //   * or found one that crosses the boundary's row while that row is tight (cones closer
  //     than any gate is wide, see one_boundary_path.hpp): its gates lie beyond the row, in
  //     a neighbouring lane. Colour-blind rows are always tight.
  // Kept out of line: inlined into run() it cost the tree search 5-18 % (benchmarks,
  // docs/performance.md).
  [[gnu::noinline]] void follow_one_boundary(const Pose2d& start, SearchOutcome* outcome, const char** msg,
                                             double* total) noexcept {
    const bool failed = *outcome == SearchOutcome::no_gate_found || *outcome == SearchOutcome::too_short;
    const bool along_row = !failed && !colour_blind(color_) && path_along_one_row();
    if (one_boundary_.build(cones_, color_, start) == BoundarySide::none) return;
    const bool crosses_row = !failed && !along_row && one_boundary_.tight() && path_crosses(one_boundary_.row());
    if (!failed && !along_row && !crosses_row) return;
    path_.resize(1);  // keep the start pose
    length_m_ = 0.0;
    for (const Eigen::Vector2d& p : one_boundary_.points()) {
      length_m_ += (p - path_.back().position).norm();
      path_.push_back(PathPoint{p, kOneBoundaryPoint, 0.0});
    }
    *outcome = SearchOutcome::one_boundary;
    *msg = crosses_row ? "the gate path crosses the tight row of cones beside the car: the path follows that row, "
                         "one_boundary.offset_m inside it"
                       : "no gate path: the path follows the one visible boundary, one_boundary.offset_m inside it";
    *total = 0.0;
  }

  // Does the gate path cross the polyline through the cones `row` (in order)?
  bool path_crosses(std::span<const std::size_t> row) const noexcept {
    for (std::size_t i = 1; i < path_.size(); ++i)
      for (std::size_t k = 1; k < row.size(); ++k)
        if (segments_cross(path_[i - 1].position, path_[i].position, cones_[row[k - 1]].position,
                           cones_[row[k]].position))
          return true;
    return false;
  }

  // Every gate of the path has two cones of one side's colour: the path walks along a row.
  bool path_along_one_row() const noexcept {
    if (path_.size() < 2) return false;
    for (std::size_t i = 1; i < path_.size(); ++i) {
      const Gate& g = gates_[static_cast<std::size_t>(path_[i].gate)];
      if (!probably_same_side_colour(g.a, g.b)) return false;
    }
    return true;
  }

  bool build_gates() noexcept {
    color_.clear();
    xy_.clear();
    mid_.clear();
    for (const Coned& c : cones_) {
      color_.push_back(gate_color_probabilities(c));
      xy_.push_back(c.position.x());
      xy_.push_back(c.position.y());
    }
    const double wmin2 = opt_.min_gate_width_m * opt_.min_gate_width_m;
    const double wmax2 = opt_.max_gate_width_m * opt_.max_gate_width_m;
    for (std::size_t i = 0; i < cones_.size(); ++i) {
      for (std::size_t j = i + 1; j < cones_.size(); ++j) {
        const Eigen::Vector2d ab = cones_[j].position - cones_[i].position;
        const double d2 = ab.squaredNorm();
        if (d2 < wmin2 || d2 > wmax2) continue;
        if (gates_.size() == cap_.max_gates) return false;
        Gate g;
        g.a = static_cast<std::uint32_t>(i);
        g.b = static_cast<std::uint32_t>(j);
        g.mid = 0.5 * (cones_[i].position + cones_[j].position);
        g.width_m = std::sqrt(d2);
        g.normal = Eigen::Vector2d(-ab.y(), ab.x()) / g.width_m;
        gates_.push_back(g);
        mid_.push_back(g.mid.x());
        mid_.push_back(g.mid.y());
      }
    }
    return true;
  }

  // Both cones probably blue, or both probably yellow (probability >= 0.5 each).
  bool probably_same_side_colour(std::size_t i, std::size_t j) const noexcept {
    return (probably(color_[i], GateColor::blue) && probably(color_[j], GateColor::blue)) ||
           (probably(color_[i], GateColor::yellow) && probably(color_[j], GateColor::yellow));
  }

  // Boundary edges (see GateTreeOptions::boundary_edge_m), with their bounding boxes.
  bool build_edges() noexcept {
    edges_.clear();
    const bool any = opt_.weight_boundary_crossing > 0.0;
    const double e2 = opt_.boundary_edge_m * opt_.boundary_edge_m;
    const double row2 = opt_.same_color_row_edge_m * opt_.same_color_row_edge_m;
    const std::size_t nc = cones_.size();
    for (std::size_t i = 0; any && i < nc; ++i) {
      const double xi = xy_[2 * i], yi = xy_[2 * i + 1];
      for (std::size_t j = i + 1; j < nc; ++j) {
        const double dx = xy_[2 * j] - xi, dy = xy_[2 * j + 1] - yi;
        const double d2 = dx * dx + dy * dy;
        if (d2 >= e2 && !(d2 < row2 && probably_same_side_colour(i, j))) continue;
        if (edges_.size() == cap_.max_edges) return false;
        Edge e;
        e.a = static_cast<std::uint32_t>(i);
        e.b = static_cast<std::uint32_t>(j);
        e.lox = std::min(xi, xi + dx);
        e.hix = std::max(xi, xi + dx);
        e.loy = std::min(yi, yi + dy);
        e.hiy = std::max(yi, yi + dy);
        edges_.push_back(e);
      }
    }
    // A lone pair (neither cone has another edge) is no row of cones: typically a false
    // positive or a swapped colour next to a real cone, which must not block the lane.
    degree_.assign(nc, 0);
    for (const Edge& e : edges_) {
      ++degree_[e.a];
      ++degree_[e.b];
    }
    std::size_t kept = 0;
    for (const Edge& e : edges_)
      if (degree_[e.a] > 1 || degree_[e.b] > 1) edges_[kept++] = e;
    edges_.resize(kept);
    return true;
  }

  // Narrow same-colour gates are two neighbours of one boundary: passing through one
  // crosses that boundary. (Not used as crossing edges: a false positive in the lane can
  // be within same_color_edge_m of a cone on each side and would close the lane.)
  void mark_boundary_gates() noexcept {
    if (opt_.weight_boundary_crossing <= 0.0) return;
    for (Gate& g : gates_)
      g.boundary_edge = g.width_m <= opt_.same_color_edge_m && probably_same_side_colour(g.a, g.b);
  }

  // Number of boundary edges the step (ax, ay) -> (bx, by) crosses, other than the two
  // gates' own cone pairs (never edges while boundary_edge_m < min_gate_width_m, which
  // valid() enforces; kept as a guard).
  double boundary_crossings(double ax, double ay, double bx, double by, std::int32_t fl,
                            std::int32_t fr, std::uint32_t L, std::uint32_t R) const noexcept {
    const double lox = std::min(ax, bx), hix = std::max(ax, bx);
    const double loy = std::min(ay, by), hiy = std::max(ay, by);
    const double dx = bx - ax, dy = by - ay;
    const double* p = xy_.data();
    int n = 0;
    for (const Edge& e : edges_) {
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
      const bool own = ((e.a == L && e.b == R) || (e.a == R && e.b == L)) ||
                       ((a == fl && b == fr) || (a == fr && b == fl));
      n += !own;
    }
    return static_cast<double>(n);
  }

  // Uniform grid with cells of search_radius_m (bigger if the map needs more cells), so a
  // node only looks at the 3 x 3 cells around it.
  void build_grid(const Pose2d& start) noexcept {
    Eigen::Vector2d lo(start.x, start.y), hi = lo;
    for (const Gate& g : gates_) {
      lo = lo.cwiseMin(g.mid);
      hi = hi.cwiseMax(g.mid);
    }
    cell_m_ = opt_.search_radius_m;
    const Eigen::Vector2d ext = hi - lo;
    // In doubles: far-apart (but finite) cones must not overflow an integer conversion.
    auto cells = [&](double c) {
      return (std::floor(ext.x() / c) + 1.0) * (std::floor(ext.y() / c) + 1.0);
    };
    while (cells(cell_m_) > static_cast<double>(cap_.max_cells)) cell_m_ *= 2.0;
    nx_ = static_cast<std::size_t>(ext.x() / cell_m_) + 1;
    ny_ = static_cast<std::size_t>(ext.y() / cell_m_) + 1;
    grid_lo_ = lo;
    cell_start_.assign(nx_ * ny_ + 1, 0);
    cell_of_.clear();
    for (const Gate& g : gates_) {
      const std::size_t c = cell_index(g.mid);
      cell_of_.push_back(static_cast<std::uint32_t>(c));
      ++cell_start_[c + 1];
    }
    for (std::size_t c = 0; c < nx_ * ny_; ++c) cell_start_[c + 1] += cell_start_[c];
    cell_gates_.assign(gates_.size(), 0);
    // Fill using cell_start_ as a cursor, then restore it.
    for (std::size_t i = 0; i < gates_.size(); ++i)
      cell_gates_[cell_start_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    for (std::size_t c = nx_ * ny_; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
    cell_start_[0] = 0;
  }
  std::size_t cell_x(double x) const noexcept {
    const double f = (x - grid_lo_.x()) / cell_m_;
    return f <= 0.0 ? 0 : f >= static_cast<double>(nx_ - 1) ? nx_ - 1 : static_cast<std::size_t>(f);
  }
  std::size_t cell_y(double y) const noexcept {
    const double f = (y - grid_lo_.y()) / cell_m_;
    return f <= 0.0 ? 0 : f >= static_cast<double>(ny_ - 1) ? ny_ - 1 : static_cast<std::size_t>(f);
  }
  std::size_t cell_index(const Eigen::Vector2d& p) const noexcept {
    return cell_y(p.y()) * nx_ + cell_x(p.x());
  }

  // Calls f(gate_index, child) for every feasible gate from `from`; `ancestors` are the
  // tree gates above (not reusable).
  template <typename F, typename Bound>
  void for_each_candidate(const Node& from, const std::int32_t* ancestors, std::size_t n_anc,
                          F&& f, Bound&& bound) const noexcept {
    const double r = opt_.search_radius_m;
    const std::size_t x0 = cell_x(from.x - r), x1 = cell_x(from.x + r);
    const std::size_t y0 = cell_y(from.y - r), y1 = cell_y(from.y + r);
    const bool may_close = length_m_ >= opt_.min_loop_length_m;
    const double fx = from.x, fy = from.y;
    const double r2 = r * r, min2 = opt_.min_step_m * opt_.min_step_m;
    const double* mid = mid_.data();
    for (std::size_t cy = y0; cy <= y1; ++cy) {
      for (std::size_t cx = x0; cx <= x1; ++cx) {
        const std::size_t c = cy * nx_ + cx;
        for (std::size_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const std::uint32_t gi = cell_gates_[k];
          // Cheap range test on plain doubles first (most gates of a cell are out of range).
          const double dx = mid[2 * gi] - fx, dy = mid[2 * gi + 1] - fy;
          const double d2 = dx * dx + dy * dy;
          if (d2 > r2 || d2 < min2) continue;
          bool closing = false;
          if (may_close) {
            closing = (gates_[gi].mid - path_.front().position).norm() <= opt_.close_radius_m;
            for (std::size_t q = 1; !closing && q <= opt_.closing_gates && q < path_.size(); ++q)
              closing = path_[q].gate == static_cast<std::int32_t>(gi);
          }
          if (used_[gi] && !closing) continue;
          bool dup = false;
          for (std::size_t q = 0; q < n_anc; ++q) dup |= ancestors[q] == static_cast<std::int32_t>(gi);
          if (dup) continue;
          Node child;
          if (!edge(from, gi, &child, bound())) continue;
          child.closing = closing;
          f(gi, child);
        }
      }
    }
  }

  // Cost of reaching gate gi from `from`; false when a hard limit rejects it or it cannot
  // beat cost_bound. Plain doubles: this is the innermost loop (Eigen is slow in Debug).
  bool edge(const Node& from, std::uint32_t gi, Node* out, double cost_bound) const noexcept {
    const Gate& g = gates_[gi];
    const double mx = mid_[2 * gi], my = mid_[2 * gi + 1];
    const double vx = mx - from.x, vy = my - from.y;
    const double d2 = vx * vx + vy * vy;
    const double r = opt_.search_radius_m;
    if (d2 > r * r || d2 < opt_.min_step_m * opt_.min_step_m || d2 == 0.0) return false;
    const double d = std::sqrt(d2);
    const double heading = std::atan2(vy, vx);
    const double dh = angle_diff(heading, from.heading);
    if (std::abs(dh) > opt_.max_heading_change_rad) return false;
    // Passage: the gate normal (oriented forward) against the tangent a smooth arc would
    // have on arrival, chord heading + dheading / 2 (zero on a circle and a straight).
    double nx = g.normal.x(), ny = g.normal.y();
    if (vx * nx + vy * ny < 0.0) {
      nx = -nx;
      ny = -ny;
    }
    const double passage = angle_diff(std::atan2(ny, nx), heading + 0.5 * dh);
    if (std::abs(passage) > opt_.max_passage_angle_rad) return false;
    // Departure: the straight step from the previous gate, against that gate's normal.
    // A step almost along the previous gate's line passes (nearly) through one of its
    // cones: typically a jump from a hairpin apex into the next lane (EUFS comp_2021).
    if (from.gate >= 0) {
      const Gate& fg = gates_[static_cast<std::size_t>(from.gate)];
      if (std::abs(vx * fg.normal.x() + vy * fg.normal.y()) < cos_max_departure_ * d) return false;
    }
    // Left cone: on the left of the travel direction.
    const double rax = xy_[2 * g.a] - mx, ray = xy_[2 * g.a + 1] - my;
    const bool a_left = vx * ray - vy * rax > 0.0;
    const std::uint32_t L = a_left ? g.a : g.b, R = a_left ? g.b : g.a;
    const auto fl = static_cast<std::uint32_t>(from.left), fr = static_cast<std::uint32_t>(from.right);
    if (from.left >= 0) {
      // A cone never changes sides between consecutive gates and the two boundary edges
      // do not cross.
      if (L == fr || R == fl) return false;
      if (L != fl && R != fr && segments_cross(fl, L, fr, R)) return false;
    }
    const GateColorProbabilities& pl = color_[L];
    const GateColorProbabilities& pr = color_[R];
    double colour = 0.0;
    for (std::size_t i = 0; i < kGateColorCount; ++i) {
      if (pl[i] == 0.0) continue;
      for (std::size_t j = 0; j < kGateColorCount; ++j) colour += pl[i] * pr[j] * color_table(i, j);
    }
    // A gate of two neighbouring cones of one boundary: passing it crosses that boundary.
    if (g.boundary_edge) colour += opt_.weight_boundary_crossing;
    const double dw = g.width_m - opt_.nominal_gate_width_m;
    out->gate = static_cast<std::int32_t>(gi);
    out->x = mx;
    out->y = my;
    out->heading = heading;
    out->left = static_cast<std::int32_t>(L);
    out->right = static_cast<std::int32_t>(R);
    out->cost = opt_.weight_distance * d + opt_.weight_width * dw * dw +
                opt_.weight_heading * dh * dh + opt_.weight_passage * passage * passage + colour;
    // The lane piece between the two gates should hold no other cone (else the step jumps
    // across a boundary, e.g. into the returning lane of a hairpin). Counted last, and only
    // when the gate can still make it (cost_bound: the worst kept sibling).
    if (out->cost > cost_bound || out->cost > opt_.max_gate_cost) return false;
    if (from.left >= 0 && opt_.weight_cone_in_lane > 0.0)
      out->cost += opt_.weight_cone_in_lane * cones_inside(fl, L, R, fr);
    // A step that passes within step_clearance_m of a cone (other than the two gates'
    // own) would run the car over it: typically a jump across a row of cones into a lane
    // beside this one, which the lane-piece test misses when the row bends.
    if (opt_.weight_cone_near_step > 0.0 && opt_.step_clearance_m > 0.0 &&
        out->cost <= opt_.max_gate_cost)
      out->cost += opt_.weight_cone_near_step * cones_near_step(from, mx, my, L, R);
    // A step across a boundary edge (two neighbouring cones of one row) leaves the lane.
    if (!edges_.empty() && out->cost <= opt_.max_gate_cost)
      out->cost += opt_.weight_boundary_crossing *
                   boundary_crossings(from.x, from.y, mx, my, from.left, from.right, L, R);
    return out->cost <= opt_.max_gate_cost;
  }

  // Number of cones within step_clearance_m of the segment from -> (mx, my), other than
  // the cones of the two gates.
  double cones_near_step(const Node& from, double mx, double my, std::uint32_t L,
                         std::uint32_t R) const noexcept {
    const double clr = opt_.step_clearance_m;
    const double ax = from.x, ay = from.y, dx = mx - ax, dy = my - ay;
    const double len2 = dx * dx + dy * dy;
    const double lox = std::min(ax, mx) - clr, hix = std::max(ax, mx) + clr;
    const double loy = std::min(ay, my) - clr, hiy = std::max(ay, my) + clr;
    const std::size_t nc = xy_.size() / 2;
    int n = 0;
    for (std::size_t i = 0; i < nc; ++i) {
      const double px = xy_[2 * i], py = xy_[2 * i + 1];
      if (px < lox || px > hix || py < loy || py > hiy) continue;
      const auto si = static_cast<std::int32_t>(i);
      if (i == L || i == R || si == from.left || si == from.right) continue;
      double u = ((px - ax) * dx + (py - ay) * dy) / len2;
      u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
      const double ex = ax + u * dx - px, ey = ay + u * dy - py;
      n += ex * ex + ey * ey < clr * clr;
    }
    return static_cast<double>(n);
  }

  // Do the segments a -> b and c -> d cross properly (each strictly separates the other's
  // ends)? Plain doubles: this is in the innermost loop (and Eigen is slow in Debug builds).
  static bool segments_cross(double ax, double ay, double bx, double by, double cx, double cy, double dx,
                             double dy) noexcept {
    auto cross = [](double ox, double oy, double ux, double uy, double vx, double vy) {
      return (ux - ox) * (vy - oy) - (uy - oy) * (vx - ox);
    };
    const double d1 = cross(ax, ay, bx, by, cx, cy), d2 = cross(ax, ay, bx, by, dx, dy);
    const double d3 = cross(cx, cy, dx, dy, ax, ay), d4 = cross(cx, cy, dx, dy, bx, by);
    return ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) &&
           ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0));
  }
  static bool segments_cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                             const Eigen::Vector2d& d) noexcept {
    return segments_cross(a.x(), a.y(), b.x(), b.y(), c.x(), c.y(), d.x(), d.y());
  }

  // Do the segments cone a -> cone b and cone c -> cone d cross (properly)?
  bool segments_cross(std::uint32_t a, std::uint32_t b, std::uint32_t c,
                      std::uint32_t d) const noexcept {
    const double* p = xy_.data();
    return segments_cross(p[2 * a], p[2 * a + 1], p[2 * b], p[2 * b + 1], p[2 * c], p[2 * c + 1], p[2 * d],
                          p[2 * d + 1]);
  }

  // Number of cones (other than the four corners) strictly inside the polygon
  // fl -> L -> R -> fr (even-odd rule), with a bounding-box pre-check.
  double cones_inside(std::uint32_t fl, std::uint32_t L, std::uint32_t R,
                      std::uint32_t fr) const noexcept {
    // Plain doubles: this is the innermost loop (and Eigen is slow in Debug builds).
    const std::uint32_t id[4] = {fl, L, R, fr};
    double qx[4], qy[4];
    for (int k = 0; k < 4; ++k) {
      qx[k] = xy_[2 * id[k]];
      qy[k] = xy_[2 * id[k] + 1];
    }
    const double lox = std::min(std::min(qx[0], qx[1]), std::min(qx[2], qx[3]));
    const double hix = std::max(std::max(qx[0], qx[1]), std::max(qx[2], qx[3]));
    const double loy = std::min(std::min(qy[0], qy[1]), std::min(qy[2], qy[3]));
    const double hiy = std::max(std::max(qy[0], qy[1]), std::max(qy[2], qy[3]));
    int n = 0;
    const std::size_t nc = xy_.size() / 2;
    const double* p = xy_.data();
    for (std::size_t i = 0; i < nc; ++i) {
      const double px = p[2 * i], py = p[2 * i + 1];
      if (px <= lox || px >= hix || py <= loy || py >= hiy) continue;
      if (i == fl || i == L || i == R || i == fr) continue;
      bool in = false;
      for (int a = 0, b = 3; a < 4; b = a++) {
        if ((qy[a] > py) != (qy[b] > py) &&
            px < (qx[b] - qx[a]) * (py - qy[a]) / (qy[b] - qy[a]) + qx[a])
          in = !in;
      }
      n += in;
    }
    return static_cast<double>(n);
  }

  // Rows: left cone colour, columns: right cone colour (blue, yellow, orange, unknown).
  double color_table(std::size_t l, std::size_t r) const noexcept {
    const double ok = opt_.color_correct_cost, org = opt_.color_orange_cost,
                 unc = opt_.color_uncertain_cost, same = opt_.color_same_cost,
                 inv = opt_.color_inverted_cost;
    const double t[4][4] = {{same, ok, org, unc},
                            {inv, same, same, same},
                            {same, org, org, unc},
                            {same, unc, unc, unc}};
    return t[l][r];
  }

  // Expands node (level, k) into level+1 slots [k*B, k*B + B), cheapest first.
  void expand(std::size_t level, std::size_t k) noexcept {
    const std::size_t B = opt_.branching;
    Node* children = &at(level + 1, k * B);
    for (std::size_t i = 0; i < B; ++i) children[i] = Node{};
    const Node& from = level == 0 ? root_ : at(level, k);
    if (level > 0 && (from.gate < 0 || from.closing)) return;
    std::array<std::int32_t, 4> anc{};
    std::size_t n_anc = 0;
    for (std::size_t l = level, idx = k; l >= 1; --l, idx /= B) anc[n_anc++] = at(l, idx).gate;
    for_each_candidate(
        from, anc.data(), n_anc,
        [&](std::uint32_t, const Node& c) {
          if (children[B - 1].gate >= 0 && c.cost >= children[B - 1].cost) return;
          std::size_t pos = B - 1;
          while (pos > 0 && (children[pos - 1].gate < 0 || c.cost < children[pos - 1].cost)) {
            children[pos] = children[pos - 1];
            --pos;
          }
          children[pos] = c;
        },
        [&] {
          return children[B - 1].gate >= 0 ? children[B - 1].cost
                                           : std::numeric_limits<double>::infinity();
        });
  }

  void initial_tree() noexcept {
    for (std::size_t l = 0; l < opt_.depth; ++l)
      for (std::size_t k = 0; k < pow_b(l); ++k) expand(l, k);
  }

  // Leaf selection, shared by the tree and the exhaustive search. A full path (depth D,
  // or ending in a loop-closing node) scores its sum of gate costs. A dead end (a leaf at
  // level l < D with no feasible gate) is one of two kinds:
  //  * inside the view (cones ahead of it): it scores its sum plus (D - l) *
  //    dead_end_level_cost, so it loses to any full path that is not much worse (e.g. one
  //    that runs on past a false positive);
  //  * at the edge of the view (no cone ahead): such dead ends all reach the end of what
  //    is seen, so among them the lowest sum wins, whatever their number of gates (a detour
  //    over a diagonal or same-side gate only adds a level). The winner then competes with
  //    the full paths with (D - l) * view_end_level_cost added.
  template <typename Payload>
  struct LeafPick {
    double best = std::numeric_limits<double>::infinity();
    double end_sum = std::numeric_limits<double>::infinity();
    std::size_t end_level = 0;
    Payload best_payload{}, end_payload{};
    bool have_best = false, have_end = false;
  };
  template <typename Payload>
  void offer_leaf(LeafPick<Payload>* pick, const Node& leaf, std::size_t level, bool full,
                  double sum, const Payload& payload) const noexcept {
    const std::size_t D = opt_.depth;
    double score = sum;
    if (!full && !leaf.closing) {
      if (!cones_ahead(leaf)) {
        if (sum < pick->end_sum) {
          pick->end_sum = sum;
          pick->end_level = level;
          pick->end_payload = payload;
          pick->have_end = true;
        }
        return;
      }
      score += static_cast<double>(D - level) * opt_.dead_end_level_cost;
    }
    if (score < pick->best) {
      pick->best = score;
      pick->best_payload = payload;
      pick->have_best = true;
    }
  }
  template <typename Payload>
  bool finish_pick(const LeafPick<Payload>& pick, Payload* out) const noexcept {
    if (pick.have_end) {
      const double score =
          pick.end_sum + static_cast<double>(opt_.depth - pick.end_level) * opt_.view_end_level_cost;
      if (!pick.have_best || score < pick.best) {
        *out = pick.end_payload;
        return true;
      }
    }
    if (!pick.have_best) return false;
    *out = pick.best_payload;
    return true;
  }

  // The cheapest leaf of the tree (see LeafPick); returns its first node.
  bool select_tree(Node* next, std::size_t* first) const noexcept {
    const std::size_t B = opt_.branching, D = opt_.depth;
    LeafPick<std::size_t> pick;
    for (std::size_t l = 1; l <= D; ++l) {
      for (std::size_t k = 0; k < pow_b(l); ++k) {
        const Node& n = at(l, k);
        if (n.gate < 0) continue;
        const bool full = n.closing || l == D;
        if (!full && at(l + 1, k * B).gate >= 0) continue;  // not a leaf
        double sum = 0.0;
        std::size_t idx = k;
        for (std::size_t q = l; q >= 1; --q, idx /= B) sum += at(q, idx).cost;
        offer_leaf(&pick, n, l, full, sum, k / pow_b(l - 1));
      }
    }
    if (!finish_pick(pick, first)) return false;
    *next = at(1, *first);
    return true;
  }
  // Is there a cone ahead of the leaf: beyond its gate (> 1 m along its heading) and
  // within search_radius_m? A path whose leaf has none has reached the edge of the view.
  bool cones_ahead(const Node& n) const noexcept {
    const double cx = std::cos(n.heading), cy = std::sin(n.heading);
    const double r2 = opt_.search_radius_m * opt_.search_radius_m;
    const std::size_t nc = xy_.size() / 2;
    for (std::size_t i = 0; i < nc; ++i) {
      const double dx = xy_[2 * i] - n.x, dy = xy_[2 * i + 1] - n.y;
      if (dx * cx + dy * cy > 1.0 && dx * dx + dy * dy <= r2) return true;
    }
    return false;
  }

  // The committed first-level node is the new root: its subtree moves up one level and
  // the new last level is grown (the other branches are dropped).
  void shift_and_regrow(std::size_t first) noexcept {
    const std::size_t D = opt_.depth;
    for (std::size_t l = 1; l < D; ++l) {
      const std::size_t w = pow_b(l);
      for (std::size_t k = 0; k < w; ++k) at(l, k) = at(l + 1, first * w + k);
    }
    if (D == 1) {
      expand(0, 0);
    } else {
      for (std::size_t k = 0; k < pow_b(D - 1); ++k) expand(D - 1, k);
    }
  }

  // Exhaustive depth-D search from root_: every feasible gate at every level, the same
  // selection rule as select_tree().
  bool step_exhaustive(Node* next) noexcept {
    pick_ = LeafPick<Node>{};
    std::array<std::int32_t, 4> anc{};
    dfs(root_, 0, 0.0, anc, Node{});
    return finish_pick(pick_, next);
  }
  void dfs(const Node& from, std::size_t level, double cost, std::array<std::int32_t, 4>& anc,
           const Node& first) noexcept {
    const bool full = level == opt_.depth || (level > 0 && from.closing);
    bool any = false;
    if (!full) {
      for_each_candidate(
          from, anc.data(), level,
          [&](std::uint32_t gi, const Node& c) {
            any = true;
            anc[level] = static_cast<std::int32_t>(gi);
            dfs(c, level + 1, cost + c.cost, anc, level == 0 ? c : first);
          },
          [] { return std::numeric_limits<double>::infinity(); });
    }
    if (level == 0 || any) return;
    offer_leaf(&pick_, from, level, full, cost, first);
  }

  GateTreeOptions opt_{};
  GateTreeCapacity cap_{};
  std::span<const Coned> cones_;
  std::vector<GateColorProbabilities> color_;
  std::vector<double> xy_;   // cone positions, x0 y0 x1 y1 ...
  std::vector<double> mid_;  // gate midpoints, same layout
  std::vector<Gate> gates_;
  struct Edge {
    std::uint32_t a = 0, b = 0;
    double lox = 0.0, hix = 0.0, loy = 0.0, hiy = 0.0;
  };
  std::vector<Edge> edges_;
  std::vector<std::uint32_t> degree_;  // boundary edges per cone
  std::vector<unsigned char> used_;
  std::vector<std::uint32_t> cell_of_, cell_gates_, cell_start_;
  Eigen::Vector2d grid_lo_ = Eigen::Vector2d::Zero();
  double cell_m_ = 8.0;
  std::size_t nx_ = 1, ny_ = 1;
  std::vector<PathPoint> path_;
  std::vector<Node> tree_;
  std::array<std::size_t, 6> level_offset_{};
  Node root_{};
  double length_m_ = 0.0;
  double cos_max_departure_ = 0.0;  // cos(max_departure_angle_rad), set by create()
  LeafPick<Node> pick_{};
  OneBoundaryPath one_boundary_;
};

}  // namespace fsd::planning
