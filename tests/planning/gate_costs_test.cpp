// SPDX-License-Identifier: MIT
// The cost terms of the gate-tree search (gate_costs.hpp), each against its closed form
// evaluated by hand, with weights chosen so that a wrong weight, a missing square or a
// swapped argument gives another value.
#include "fsd/planning/gate_costs.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "fsd/planning/boundary_edges.hpp"

namespace {

using fsd::planning::GateColorProbabilities;
using fsd::planning::GateTreeOptions;
namespace pl = fsd::planning;

GateTreeOptions weights() {
  GateTreeOptions o;
  o.weight_distance = 0.5;
  o.weight_width = 2.0;
  o.nominal_gate_width_m = 3.5;
  o.weight_heading = 6.0;
  o.weight_passage = 5.0;
  o.color_correct_cost = 0.1;
  o.color_orange_cost = 0.2;
  o.color_uncertain_cost = 1.0;
  o.color_same_cost = 8.0;
  o.color_inverted_cost = 30.0;
  o.weight_cone_in_lane = 3.0;
  o.weight_cone_near_step = 9.0;
  o.weight_boundary_crossing = 25.0;
  return o;
}

constexpr GateColorProbabilities kBlue{1.0, 0.0, 0.0, 0.0};
constexpr GateColorProbabilities kYellow{0.0, 1.0, 0.0, 0.0};
constexpr GateColorProbabilities kOrange{0.0, 0.0, 1.0, 0.0};

TEST(GateCosts, DistanceIsWeightTimesStepLength) {
  // 0.5 * 4 m = 2.
  EXPECT_DOUBLE_EQ(pl::distance_cost(weights(), 4.0), 2.0);
  EXPECT_DOUBLE_EQ(pl::distance_cost(weights(), 0.0), 0.0);
}

TEST(GateCosts, WidthIsWeightTimesSquaredDeviationFromNominal) {
  // 2 * (5 - 3.5)^2 = 4.5, and the same below the nominal width: 2 * (2.5 - 3.5)^2 = 2.
  EXPECT_DOUBLE_EQ(pl::width_cost(weights(), 5.0), 4.5);
  EXPECT_DOUBLE_EQ(pl::width_cost(weights(), 2.5), 2.0);
  EXPECT_DOUBLE_EQ(pl::width_cost(weights(), 3.5), 0.0);
}

TEST(GateCosts, HeadingIsWeightTimesSquaredHeadingChange) {
  // 6 * 0.5^2 = 1.5 for either turn direction.
  EXPECT_DOUBLE_EQ(pl::heading_cost(weights(), 0.5), 1.5);
  EXPECT_DOUBLE_EQ(pl::heading_cost(weights(), -0.5), 1.5);
}

TEST(GateCosts, PassageIsWeightTimesSquaredPassageAngle) {
  // 5 * 0.2^2 = 0.2.
  EXPECT_DOUBLE_EQ(pl::passage_cost(weights(), 0.2), 0.2);
  EXPECT_DOUBLE_EQ(pl::passage_cost(weights(), -0.4), 0.8);
}

TEST(GateCosts, ColourOfCertainConesIsTheTableEntry) {
  const GateTreeOptions o = weights();
  EXPECT_DOUBLE_EQ(pl::colour_cost(o, kBlue, kYellow), 0.1);    // correct
  EXPECT_DOUBLE_EQ(pl::colour_cost(o, kYellow, kBlue), 30.0);   // inverted
  EXPECT_DOUBLE_EQ(pl::colour_cost(o, kBlue, kBlue), 8.0);      // same colour
  EXPECT_DOUBLE_EQ(pl::colour_cost(o, kOrange, kYellow), 0.2);  // orange with a correct partner
  EXPECT_DOUBLE_EQ(pl::colour_cost(o, kYellow, kOrange), 8.0);  // yellow on the left
}

TEST(GateCosts, ColourOfUncertainConesIsTheExpectedTableEntry) {
  // Left 0.5 blue / 0.5 unknown, right 0.75 yellow / 0.25 orange:
  // 0.5 * (0.75 * 0.1 + 0.25 * 0.2) + 0.5 * (0.75 * 1 + 0.25 * 1) = 0.0625 + 0.5 = 0.5625.
  const GateColorProbabilities left{0.5, 0.0, 0.0, 0.5};
  const GateColorProbabilities right{0.0, 0.75, 0.25, 0.0};
  EXPECT_DOUBLE_EQ(pl::colour_cost(weights(), left, right), 0.5625);
}

TEST(GateCosts, ConeCountTermsAreWeightTimesCount) {
  const GateTreeOptions o = weights();
  EXPECT_DOUBLE_EQ(pl::cone_in_lane_cost(o, 2.0), 6.0);
  EXPECT_DOUBLE_EQ(pl::cone_near_step_cost(o, 2.0), 18.0);
  EXPECT_DOUBLE_EQ(pl::boundary_crossing_cost(o, 1.0), 25.0);
}

TEST(GateCosts, ConesInsideTheLanePieceAreCountedWithoutItsCorners) {
  // Lane piece fl (0,0) -> L (4,0) -> R (4,3) -> fr (0,3); cone 4 inside, cone 5 outside.
  const std::vector<double> xy{0, 0, 4, 0, 4, 3, 0, 3, 2, 1.5, 5, 1.5};
  EXPECT_DOUBLE_EQ(pl::count_cones_inside(xy, 0, 1, 2, 3), 1.0);
  // Without the inner cone nothing is inside.
  const std::vector<double> corners(xy.begin(), xy.begin() + 8);
  EXPECT_DOUBLE_EQ(pl::count_cones_inside(corners, 0, 1, 2, 3), 0.0);
}

TEST(GateCosts, ConesNearTheStepAreThoseWithinTheClearance) {
  // Step (0,0) -> (10,0), clearance 0.7: cone 0 at 0.5 m counts, cone 1 at 0.8 m does not,
  // cone 2 at 0.5 m beyond the end is 0.5 m from the end point and counts, cone 3 at 0.1 m
  // is the reached gate's own cone L and is skipped, cone 4 at (10.5, 0.5) is sqrt(0.5) =
  // 0.707 m from the end point and does not count.
  const std::vector<double> xy{5, 0.5, 5, -0.8, 10.5, 0, 3, 0.1, 10.5, 0.5};
  EXPECT_DOUBLE_EQ(pl::count_cones_near_step(xy, 0, 0, 10, 0, 0.7, -1, -1, 3, 3), 2.0);
  EXPECT_DOUBLE_EQ(pl::count_cones_near_step(xy, 0, 0, 10, 0, 0.4, -1, -1, 3, 3), 0.0);
}

TEST(GateCosts, BoundaryCrossingsCountTheEdgesTheStepCrosses) {
  // Edge 0-1 from (5,-1) to (5,1) crosses the step (0,0) -> (10,0); edge 2-3 at x = 12 lies
  // beyond it.
  const std::vector<double> xy{5, -1, 5, 1, 12, -1, 12, 1};
  std::vector<pl::BoundaryEdge> edges(2);
  edges[0] = {0, 1, 5, 5, -1, 1};
  edges[1] = {2, 3, 12, 12, -1, 1};
  EXPECT_DOUBLE_EQ(pl::count_boundary_crossings(edges, xy, 0, 0, 10, 0, -1, -1, 4, 5), 1.0);
  // The reached gate's own pair is no crossing.
  EXPECT_DOUBLE_EQ(pl::count_boundary_crossings(edges, xy, 0, 0, 10, 0, -1, -1, 0, 1), 0.0);
}

TEST(GateCosts, SegmentsCrossOnlyProperly) {
  EXPECT_TRUE(pl::segments_cross(0, 0, 2, 2, 0, 2, 2, 0));
  EXPECT_FALSE(pl::segments_cross(0, 0, 1, 1, 0, 2, 2, 2));  // apart
  EXPECT_FALSE(pl::segments_cross(0, 0, 2, 0, 1, 0, 1, 1));  // touching an end is no crossing
}

}  // namespace
