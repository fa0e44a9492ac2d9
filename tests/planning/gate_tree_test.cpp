// SPDX-License-Identifier: MIT
#include "fsd/planning/gate_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "alloc_counter.hpp"

namespace {

using fsd::ConeColor;
using fsd::Coned;
using fsd::Pose2d;
using fsd::planning::GateTreeCapacity;
using fsd::planning::GateTreeOptions;
using fsd::planning::GateTreePlanner;
using fsd::planning::SearchOutcome;
constexpr double kPi = std::numbers::pi;

Coned cone(double x, double y, ConeColor c) {
  Coned k;
  k.position = {x, y};
  k.color = c;
  return k;
}

// Straight lane along +x, width 3.5 m, cones every 5 m from x = 0 to 50.
std::vector<Coned> straight(ConeColor left = ConeColor::blue, ConeColor right = ConeColor::yellow) {
  std::vector<Coned> v;
  for (int i = 0; i <= 10; ++i) {
    v.push_back(cone(5.0 * i, 1.75, left));
    v.push_back(cone(5.0 * i, -1.75, right));
  }
  return v;
}

// Counter-clockwise circle of centre radius R, cones every ~4 m on the centreline.
std::vector<Coned> ring(double R, bool colours = true) {
  std::vector<Coned> v;
  const int n = static_cast<int>(std::round(2 * kPi * R / 4.0));
  for (int k = 0; k < n; ++k) {
    const double a = 2 * kPi * k / n;
    const Eigen::Vector2d u(std::cos(a), std::sin(a));
    Coned in = cone(0, 0, colours ? ConeColor::blue : ConeColor::unknown);
    in.position = (R - 1.75) * u;
    Coned out = cone(0, 0, colours ? ConeColor::yellow : ConeColor::unknown);
    out.position = (R + 1.75) * u;
    v.push_back(in);
    v.push_back(out);
  }
  return v;
}

GateTreePlanner make(const GateTreeOptions& o = {}) {
  auto p = GateTreePlanner::create(o);
  EXPECT_TRUE(p) << p.error().to_string();
  return std::move(*p);
}

TEST(GateTree, StraightLaneFollowsTheMiddle) {
  auto planner = make();
  const auto cones = straight();
  const auto r = planner.search(cones, Pose2d{-2.0, 0.0, 0.0});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.outcome, SearchOutcome::end_of_gates);
  ASSERT_GE(r.gate_count(), 10u);
  double last_x = -1e9;
  for (const auto& p : r.path) {
    EXPECT_NEAR(p.position.y(), 0.0, 1e-9);
    EXPECT_GT(p.position.x(), last_x);
    last_x = p.position.x();
  }
  EXPECT_NEAR(last_x, 50.0, 1e-9);
  // The square gates (perpendicular passage, nominal width), not the diagonal ones.
  for (std::size_t i = 1; i < r.path.size(); ++i)
    EXPECT_NEAR(std::fmod(r.path[i].position.x(), 5.0), 0.0, 1e-9);
}

// The end of a colour-blind local view (generated track seed 1, pose 2): three cross
// pairs 4.89 m apart, nothing beyond. The old rule "a full-depth path always beats a dead
// end" made the search detour over a same-side gate (3-4) and a diagonal one to reach
// depth 3, a zig-zag across the boundary; the dead end that reaches the edge of the view
// now competes with it and wins.
TEST(GateTree, EndOfViewDoesNotZigZagToReachFullDepth) {
  std::vector<Coned> v;
  for (double x : {5.76, 10.65, 15.54}) {
    v.push_back(cone(x, 1.82, ConeColor::unknown));
    v.push_back(cone(x, -1.82, ConeColor::unknown));
  }
  auto check = [&](const GateTreeOptions& o) {
    auto planner = make(o);
    const auto r = planner.search(v, Pose2d{});
    EXPECT_TRUE(r.ok()) << r.message;
    double worst = 0.0;
    for (const auto& p : r.path) worst = std::max(worst, std::abs(p.position.y()));
    return std::make_pair(r.gate_count(), worst);
  };
  const auto now = check(GateTreeOptions{});
  EXPECT_EQ(now.first, 3u);
  EXPECT_LT(now.second, 1e-9);  // every gate a cross pair, on the centreline
  GateTreeOptions old;
  old.dead_end_level_cost = old.view_end_level_cost = 1e6;  // the old selection rule
  old.max_departure_angle_rad = kPi / 2;  // (the departure limit alone also rejects the detour)
  const auto before = check(old);
  EXPECT_GT(before.second, 1.0);  // the detour leaves the centreline by > 1 m
}

TEST(GateTree, ClosedRingClosesTheLoopWithAndWithoutColours) {
  for (bool colours : {true, false}) {
    auto planner = make();
    const double R = 15.0;
    const auto cones = ring(R, colours);
    // Start on the centreline heading counter-clockwise.
    const auto r = planner.search(cones, Pose2d{R, 0.0, kPi / 2});
    ASSERT_EQ(r.outcome, SearchOutcome::closed_loop) << r.message << " colours=" << colours;
    EXPECT_NEAR(r.length_m, 2 * kPi * R, 0.05 * 2 * kPi * R);
    for (const auto& p : r.path) EXPECT_NEAR(p.position.norm(), R, 0.1);
    // Counter-clockwise all the way round.
    for (std::size_t i = 1; i + 1 < r.path.size(); ++i) {
      const Eigen::Vector2d a = r.path[i].position, b = r.path[i + 1].position;
      EXPECT_GT(a.x() * b.y() - a.y() * b.x(), 0.0);
    }
  }
}

TEST(GateTree, TreeSearchMatchesExhaustiveSearchOnSimpleTracks) {
  auto planner = make();
  const auto s = straight();
  std::vector<Eigen::Vector2d> tree, brute;
  // Near the end of the cones the two may differ (the exhaustive search finds full-depth
  // detours through diagonal gates the 3 x 3 tree did not keep), so compare up to x = 35.
  auto r = planner.search(s, Pose2d{-2.0, 0.0, 0.0});
  for (const auto& p : r.path)
    if (p.position.x() <= 35.0) tree.push_back(p.position);
  auto e = planner.search_exhaustive(s, Pose2d{-2.0, 0.0, 0.0});
  for (const auto& p : e.path)
    if (p.position.x() <= 35.0) brute.push_back(p.position);
  EXPECT_EQ(tree, brute);
  EXPECT_EQ(r.outcome, e.outcome);
  const auto c = ring(12.0);
  tree.clear();
  brute.clear();
  r = planner.search(c, Pose2d{12.0, 0.0, kPi / 2});
  for (const auto& p : r.path) tree.push_back(p.position);
  e = planner.search_exhaustive(c, Pose2d{12.0, 0.0, kPi / 2});
  for (const auto& p : e.path) brute.push_back(p.position);
  EXPECT_EQ(tree, brute);
  EXPECT_EQ(e.outcome, SearchOutcome::closed_loop);
  EXPECT_NEAR(r.total_cost, e.total_cost, 1e-9);
}

TEST(GateTree, ColourCostsRankCorrectUncertainSameInverted) {
  GateTreeOptions only_square;
  only_square.max_gate_width_m = 4.0;  // no diagonal gates: the geometry is identical
  only_square.max_gate_cost = 100.0;   // keep the inverted gates
  only_square.one_boundary_fallback = false;  // a blue|blue lane is costed, not replaced
  auto planner = make(only_square);
  auto cost = [&](ConeColor l, ConeColor r) {
    const auto cones = straight(l, r);
    const auto res = planner.search(cones, Pose2d{-2.0, 0.0, 0.0});
    EXPECT_TRUE(res.ok());
    EXPECT_EQ(res.gate_count(), 11u);
    return res.total_cost / static_cast<double>(res.gate_count());
  };
  const GateTreeOptions o;
  const double correct = cost(ConeColor::blue, ConeColor::yellow);
  const double unknown = cost(ConeColor::unknown, ConeColor::unknown);
  const double same = cost(ConeColor::blue, ConeColor::blue);
  const double inverted = cost(ConeColor::yellow, ConeColor::blue);
  // Same geometry everywhere, so the differences are the colour costs exactly.
  EXPECT_NEAR(unknown - correct, o.color_uncertain_cost - o.color_correct_cost, 1e-9);
  EXPECT_NEAR(same - correct, o.color_same_cost - o.color_correct_cost, 1e-9);
  EXPECT_NEAR(inverted - correct, o.color_inverted_cost - o.color_correct_cost, 1e-9);
  // A colour belief spreads the cost by its probabilities: 50 % blue / 50 % unknown left.
  auto cones = straight();
  for (auto& c : cones)
    if (c.color == ConeColor::blue) {
      c.belief.add(ConeColor::blue);
      c.belief.add(ConeColor::unknown);
    }
  const auto res = planner.search(cones, Pose2d{-2.0, 0.0, 0.0});
  EXPECT_NEAR(res.total_cost / 11.0 - correct, 0.5 * o.color_uncertain_cost, 1e-6);
}

TEST(GateTree, ColourPicksTheRightLaneAtAFork) {
  // Two parallel candidate lanes ahead: the one with blue left / yellow right wins.
  std::vector<Coned> cones;
  for (int i = 0; i <= 6; ++i) {
    cones.push_back(cone(4.0 * i, 1.75, ConeColor::blue));
    cones.push_back(cone(4.0 * i, -1.75, ConeColor::yellow));
    cones.push_back(cone(4.0 * i, -5.25, ConeColor::blue));  // the wrong (inverted) lane
  }
  auto planner = make();
  const auto r = planner.search(cones, Pose2d{-2.0, -1.75, 0.0});  // between both lanes
  ASSERT_TRUE(r.ok());
  for (std::size_t i = 1; i < r.path.size(); ++i) EXPECT_NEAR(r.path[i].position.y(), 0.0, 1e-9);
}

TEST(GateTree, BadInputGivesAClearOutcome) {
  auto planner = make();
  auto r = planner.search({}, Pose2d{});
  EXPECT_EQ(r.outcome, SearchOutcome::no_gate_found);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.status().ok());
  auto cones = straight();
  cones[7].position.x() = std::nan("");
  r = planner.search(cones, Pose2d{});
  EXPECT_EQ(r.outcome, SearchOutcome::invalid_input);
  EXPECT_EQ(r.bad_index, 7u);
  EXPECT_EQ(r.status().code(), fsd::StatusCode::invalid_argument);
  r = planner.search(straight(), Pose2d{0, std::numeric_limits<double>::infinity(), 0});
  EXPECT_EQ(r.outcome, SearchOutcome::invalid_input);
  // All cones behind the car.
  r = planner.search(straight(), Pose2d{60.0, 0.0, 0.0});
  EXPECT_EQ(r.outcome, SearchOutcome::no_gate_found);
  EXPECT_TRUE(r.path.size() <= 1);
  // Facing away.
  r = planner.search(straight(), Pose2d{-2.0, 0.0, kPi});
  EXPECT_EQ(r.outcome, SearchOutcome::no_gate_found);
  // Only one boundary, colour-blind (cones every 4 m): no gate, no side: a clear status.
  std::vector<Coned> one;
  for (int i = 0; i < 10; ++i) one.push_back(cone(4.0 * i, 1.75, ConeColor::unknown));
  r = planner.search(one, Pose2d{});
  EXPECT_FALSE(r.ok()) << to_string(r.outcome);
  EXPECT_LE(r.gate_count(), 1u);
  // Two gates only: too short (without the one-boundary fallback, which would follow a row).
  GateTreeOptions gates_only;
  gates_only.one_boundary_fallback = false;
  auto strict = make(gates_only);
  std::vector<Coned> two = {cone(3, 1.75, ConeColor::blue), cone(3, -1.75, ConeColor::yellow),
                            cone(7, 1.75, ConeColor::blue), cone(7, -1.75, ConeColor::yellow)};
  r = strict.search(two, Pose2d{});
  EXPECT_EQ(r.outcome, SearchOutcome::too_short);
  EXPECT_EQ(r.gate_count(), 2u);
  // Far-apart finite cones (a corrupt map) do not break the grid.
  auto far = straight();
  far[0].position = {1e200, -1e200};
  far[1].position = {-1e150, 1e180};
  r = planner.search(far, Pose2d{-2.0, 0.0, 0.0});
  EXPECT_TRUE(r.ok()) << to_string(r.outcome);
  // The planner is still fine afterwards.
  EXPECT_TRUE(planner.search(straight(), Pose2d{-2.0, 0, 0}).ok());
}

TEST(GateTree, CapacityAndOptionsAreChecked) {
  GateTreeOptions o;
  o.branching = 0;
  std::string why;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("branching"), std::string::npos);
  EXPECT_FALSE(GateTreePlanner::create(o));
  o = {};
  o.search_radius_m = std::nan("");
  EXPECT_FALSE(GateTreePlanner::create(o));
  o = {};
  o.min_gate_width_m = 7.0;
  EXPECT_FALSE(GateTreePlanner::create(o));
  o = {};
  o.color_same_cost = -1.0;
  EXPECT_FALSE(GateTreePlanner::create(o));
  o = {};
  o.one_boundary.min_clearance_m = o.one_boundary.offset_m;  // the path would touch its own row
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("one_boundary.min_clearance_m"), std::string::npos);
  o = {};
  o.one_boundary.max_cones = 1;
  EXPECT_FALSE(GateTreePlanner::create(o));
  o = {};
  o.one_boundary.tight_row_spacing_m = o.min_gate_width_m + 0.1;  // a row step could be a gate
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("tight_row_spacing_m"), std::string::npos);
  o.one_boundary.tight_row_spacing_m = std::nan("");
  EXPECT_FALSE(o.valid(&why));
  o = {};
  o.one_boundary.first_step_max_turn_rad = 4.0;  // beyond pi
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("first_step_max_turn_rad"), std::string::npos);
  o = {};
  o.one_boundary.tight_row_min_cones = 1;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("tight_row_min_cones"), std::string::npos);
  o = {};
  o.max_departure_angle_rad = 2.0;  // beyond pi/2
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("max_departure_angle_rad"), std::string::npos);
  GateTreeCapacity cap;
  cap.max_cones = 10;
  auto p = GateTreePlanner::create({}, cap);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->search(straight(), Pose2d{}).outcome, SearchOutcome::capacity_exceeded);
  cap.max_cones = 100;
  cap.max_gates = 5;
  p = GateTreePlanner::create({}, cap);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->search(straight(), Pose2d{}).outcome, SearchOutcome::capacity_exceeded);
}

// Lane A (|y| < 1.75) ends at x = 10.2; lane B runs on beside it (1.75 < y < 5.25) to
// x = 30, behind the row y = 1.75 they share. Cones every 1.7 m, colour-blind, so only
// geometry can tell that stepping from the end of lane A into lane B crosses that row.
std::vector<Coned> lane_ending_beside_another() {
  std::vector<Coned> v;
  for (int i = 0; 1.7 * i <= 30.0; ++i) {
    const double x = 1.7 * i;
    v.push_back(cone(x, 1.75, ConeColor::unknown));
    v.push_back(cone(x, 5.25, ConeColor::unknown));
    if (x <= 10.2 + 1e-9) v.push_back(cone(x, -1.75, ConeColor::unknown));
  }
  return v;
}
double max_path_y(const fsd::planning::SearchResult& r) {
  double y = -1e9;
  for (const auto& p : r.path) y = std::max(y, p.position.y());
  return y;
}

TEST(GateTree, StepAcrossARowOfConesIsRejected) {
  const auto cones = lane_ending_beside_another();
  auto planner = make();
  const auto r = planner.search(cones, Pose2d{0.5, 0.0, 0.0});
  ASSERT_TRUE(r.ok()) << r.message;
  // It never enters lane B. (Its last point may lie on the row itself: a gate of two
  // cones of that row, 3.4 m apart, is a boundary touch at the end of the view that the
  // boundary edges do not reject; see docs/planning.md, Limits.)
  EXPECT_LE(max_path_y(r), 1.75 + 1e-9);
  EXPECT_GT(r.path.back().position.x(), 8.0);
  // Without boundary edges the path jumps across the row into lane B (the lane-piece and
  // near-step terms do not see that step: no cone inside it or within 0.5 m of it).
  GateTreeOptions o;
  o.weight_boundary_crossing = 0.0;
  auto without = make(o);
  const auto w = without.search(cones, Pose2d{0.5, 0.0, 0.0});
  ASSERT_TRUE(w.ok()) << w.message;
  EXPECT_GT(max_path_y(w), 3.0);
}

TEST(GateTree, BoundaryEdgeOptionsAreChecked) {
  GateTreeOptions o;
  o.boundary_edge_m = o.min_gate_width_m;  // an edge must be shorter than any gate
  EXPECT_FALSE(GateTreePlanner::create(o));
  o = {};
  o.same_color_row_edge_m = o.min_gate_width_m;
  EXPECT_FALSE(GateTreePlanner::create(o));
  o = {};
  o.weight_boundary_crossing = -1.0;
  EXPECT_FALSE(GateTreePlanner::create(o));
  GateTreeCapacity cap;
  cap.max_edges = 3;
  auto p = GateTreePlanner::create({}, cap);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->search(lane_ending_beside_another(), Pose2d{0.5, 0.0, 0.0}).outcome,
            SearchOutcome::capacity_exceeded);
}

TEST(GateTree, DepthAndBranchingOptionsWork) {
  for (std::size_t d : {1u, 2u, 3u, 4u})
    for (std::size_t b : {1u, 2u, 3u, 4u}) {
      GateTreeOptions o;
      o.depth = d;
      o.branching = b;
      auto planner = make(o);
      const auto r = planner.search(ring(15.0), Pose2d{15.0, 0.0, kPi / 2});
      EXPECT_EQ(r.outcome, SearchOutcome::closed_loop) << d << "x" << b;
    }
}

TEST(GateTree, SearchAllocatesNothingAfterCreate) {
  auto planner = make();
  const auto cones = ring(15.0);
  const auto s = straight();
  const auto rows = lane_ending_beside_another();
  std::vector<Coned> blue_row;
  for (int i = 0; i < 10; ++i) blue_row.push_back(cone(4.0 * i, 1.75, ConeColor::blue));
  // Colour-blind, 2 m apart: the colour-blind row.
  std::vector<Coned> unknown_row;
  for (int i = 1; i < 10; ++i) unknown_row.push_back(cone(2.0 * i, 1.75, ConeColor::unknown));
  // Coloured, 2 m apart, then the next lane's row: a tight coloured row.
  std::vector<Coned> tight_rows;
  for (double x : {1.0, 3.0, 5.0}) tight_rows.push_back(cone(x, 1.5, ConeColor::blue));
  for (double x : {7.5, 9.5, 11.5, 13.5}) tight_rows.push_back(cone(x, -1.5, ConeColor::blue));
  (void)planner.search(cones, Pose2d{15.0, 0.0, kPi / 2});
  (void)planner.search(blue_row, Pose2d{});
  (void)planner.search(unknown_row, Pose2d{});
  (void)planner.search(tight_rows, Pose2d{});
  (void)planner.search(rows, Pose2d{0.5, 0.0, 0.0});
  fsd::testing::AllocationCounter counter;
  for (int i = 0; i < 3; ++i) {
    const auto r = planner.search(cones, Pose2d{15.0, 0.0, kPi / 2});
    EXPECT_EQ(r.outcome, SearchOutcome::closed_loop);
    const auto q = planner.search(s, Pose2d{-2.0, 0.0, 0.0});
    EXPECT_TRUE(q.ok());
    (void)planner.search_exhaustive(s, Pose2d{-2.0, 0.0, 0.0});
    // Closely spaced cones: boundary edges are built and tested too.
    (void)planner.search(rows, Pose2d{0.5, 0.0, 0.0});
    // One row of blue cones: the one-boundary fallback.
    EXPECT_EQ(planner.search(blue_row, Pose2d{}).outcome, SearchOutcome::one_boundary);
    EXPECT_EQ(planner.search(unknown_row, Pose2d{}).outcome, SearchOutcome::one_boundary);
    EXPECT_EQ(planner.search(tight_rows, Pose2d{}).outcome, SearchOutcome::one_boundary);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
