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
// a cost depends on the previous two gates only): the sum of the terms of gate_costs.hpp
// (distance, width, heading, passage, colour, cones in the lane piece, cones near the
// step, boundary edges crossed, + w_b when g is a narrow same-colour gate). Hard limits:
// range (min_step_m, search_radius_m], heading change, passage angle, departure angle
// (the step against n's own gate normal), max_gate_cost; a cone may not change sides
// between consecutive gates and the two boundary edges between them may not cross.
// Selection: the lowest score over the tree's leaves (leaf_pick.hpp).
//
// Parts: options (gate_tree_options.hpp), result (gate_tree_result.hpp), gates
// (gate_building.hpp), boundary edges (boundary_edges.hpp), the spatial grid
// (gate_grid.hpp), the cost terms (gate_costs.hpp), the leaf selection (leaf_pick.hpp).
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
#include "fsd/planning/boundary_edges.hpp"
#include "fsd/planning/gate_building.hpp"
#include "fsd/planning/gate_costs.hpp"
#include "fsd/planning/gate_grid.hpp"
#include "fsd/planning/gate_tree_options.hpp"
#include "fsd/planning/gate_tree_result.hpp"
#include "fsd/planning/gates.hpp"
#include "fsd/planning/leaf_pick.hpp"
#include "fsd/planning/one_boundary_path.hpp"

namespace fsd::planning {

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
    p.grid_.reserve(capacity.max_gates, capacity.max_cells);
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
    if (!build_gates(opt_, cones_, cap_.max_gates, color_, xy_, gates_, mid_)) return fail(SearchOutcome::capacity_exceeded, "more gates than GateTreeCapacity::max_gates");
    if (!build_boundary_edges(opt_, xy_, color_, cap_.max_edges, edges_, degree_)) return fail(SearchOutcome::capacity_exceeded, "more boundary edges than GateTreeCapacity::max_edges");
    mark_boundary_gates(opt_, color_, gates_);
    grid_.build(start, gates_, opt_.search_radius_m, cap_.max_cells);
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
      if (!probably_same_side_colour(color_[g.a], color_[g.b])) return false;
    }
    return true;
  }

  // Calls f(gate_index, child) for every feasible gate from `from`; `ancestors` are the
  // tree gates above (not reusable).
  template <typename F, typename Bound>
  void for_each_candidate(const Node& from, const std::int32_t* ancestors, std::size_t n_anc,
                          F&& f, Bound&& bound) const noexcept {
    const double r = opt_.search_radius_m;
    const bool may_close = length_m_ >= opt_.min_loop_length_m;
    const double fx = from.x, fy = from.y;
    const double r2 = r * r, min2 = opt_.min_step_m * opt_.min_step_m;
    const double* mid = mid_.data();
    grid_.for_each_near(fx, fy, r, [&](std::uint32_t gi) {
      // Cheap range test on plain doubles first (most gates of a cell are out of range).
      const double dx = mid[2 * gi] - fx, dy = mid[2 * gi + 1] - fy;
      const double d2 = dx * dx + dy * dy;
      if (d2 > r2 || d2 < min2) return;
      bool closing = false;
      if (may_close) {
        closing = (gates_[gi].mid - path_.front().position).norm() <= opt_.close_radius_m;
        for (std::size_t q = 1; !closing && q <= opt_.closing_gates && q < path_.size(); ++q)
          closing = path_[q].gate == static_cast<std::int32_t>(gi);
      }
      if (used_[gi] && !closing) return;
      bool dup = false;
      for (std::size_t q = 0; q < n_anc; ++q) dup |= ancestors[q] == static_cast<std::int32_t>(gi);
      if (dup) return;
      Node child;
      if (!edge(from, gi, &child, bound())) return;
      child.closing = closing;
      f(gi, child);
    });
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
      if (L != fl && R != fr && cone_segments_cross(fl, L, fr, R)) return false;
    }
    double colour = colour_cost(opt_, color_[L], color_[R]);
    // A gate of two neighbouring cones of one boundary: passing it crosses that boundary.
    if (g.boundary_edge) colour += opt_.weight_boundary_crossing;
    out->gate = static_cast<std::int32_t>(gi);
    out->x = mx;
    out->y = my;
    out->heading = heading;
    out->left = static_cast<std::int32_t>(L);
    out->right = static_cast<std::int32_t>(R);
    out->cost = distance_cost(opt_, d) + width_cost(opt_, g.width_m) + heading_cost(opt_, dh) +
                passage_cost(opt_, passage) + colour;
    // The lane piece between the two gates should hold no other cone (else the step jumps
    // across a boundary, e.g. into the returning lane of a hairpin). Counted last, and only
    // when the gate can still make it (cost_bound: the worst kept sibling).
    if (out->cost > cost_bound || out->cost > opt_.max_gate_cost) return false;
    if (from.left >= 0 && opt_.weight_cone_in_lane > 0.0)
      out->cost += cone_in_lane_cost(opt_, count_cones_inside(xy_, fl, L, R, fr));
    // A step that passes within step_clearance_m of a cone (other than the two gates'
    // own) would run the car over it: typically a jump across a row of cones into a lane
    // beside this one, which the lane-piece test misses when the row bends.
    if (opt_.weight_cone_near_step > 0.0 && opt_.step_clearance_m > 0.0 &&
        out->cost <= opt_.max_gate_cost)
      out->cost += cone_near_step_cost(
          opt_, count_cones_near_step(xy_, from.x, from.y, mx, my, opt_.step_clearance_m, from.left, from.right, L, R));
    // A step across a boundary edge (two neighbouring cones of one row) leaves the lane.
    if (!edges_.empty() && out->cost <= opt_.max_gate_cost)
      out->cost += boundary_crossing_cost(
          opt_, count_boundary_crossings(edges_, xy_, from.x, from.y, mx, my, from.left, from.right, L, R));
    return out->cost <= opt_.max_gate_cost;
  }

  // Do the segments cone a -> cone b and cone c -> cone d cross (properly)?
  bool cone_segments_cross(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) const noexcept {
    const double* p = xy_.data();
    return segments_cross(p[2 * a], p[2 * a + 1], p[2 * b], p[2 * b + 1], p[2 * c], p[2 * c + 1], p[2 * d],
                          p[2 * d + 1]);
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

  // Offers a leaf to the selection (leaf_pick.hpp); whether cones lie ahead of it is only
  // looked at for a dead end.
  template <typename Payload>
  void offer_leaf(LeafPick<Payload>* pick, const Node& leaf, std::size_t level, bool full,
                  double sum, const Payload& payload) const noexcept {
    pick->offer(level, full || leaf.closing, [&] { return cones_ahead(leaf); }, sum, payload, opt_.depth,
                opt_.dead_end_level_cost);
  }
  template <typename Payload>
  bool finish_pick(const LeafPick<Payload>& pick, Payload* out) const noexcept {
    return pick.finish(opt_.depth, opt_.view_end_level_cost, out);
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
  std::vector<BoundaryEdge> edges_;
  std::vector<std::uint32_t> degree_;  // boundary edges per cone
  std::vector<unsigned char> used_;
  GateGrid grid_;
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
