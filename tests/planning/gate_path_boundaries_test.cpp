// SPDX-License-Identifier: MIT
// planning::gate_path_boundaries on a ring of gates whose cones are listed in either order:
// the left line is the inner ring (counter-clockwise) in driving order, the right one the
// outer ring, each cone once; cones that are no gate's stay out.
#include "fsd/planning/gate_path_boundaries.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace fsd::planning {
namespace {

TEST(GatePathBoundaries, ListEachSideInDrivingOrderWhateverTheGatesConeOrder) {
  for (bool ccw : {true, false}) {
    std::vector<Coned> cones;
    std::vector<Gate> gates;
    std::vector<PathPoint> path{PathPoint{Eigen::Vector2d(10.0, -1.0), kStartPoint, 0.0}};
    const int n = 24;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * i / n * (ccw ? 1.0 : -1.0);
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      Coned inner, outer;
      inner.position = 8.5 * dir;
      outer.position = 11.5 * dir;
      cones.push_back(inner);
      cones.push_back(outer);
      Gate g;
      const auto in = static_cast<std::uint32_t>(2 * i), out = in + 1;
      g.a = i % 2 ? in : out;  // alternate which cone is first
      g.b = i % 2 ? out : in;
      g.mid = 10.0 * dir;
      gates.push_back(g);
      path.push_back(PathPoint{g.mid, i, 0.0});
    }
    path.push_back(PathPoint{gates[0].mid, 0, 0.0});  // the closing gate repeats
    Coned stray;
    stray.position = Eigen::Vector2d(0.0, 0.0);
    cones.push_back(stray);
    const GatePathBoundaries b = gate_path_boundaries(path, gates, cones);
    ASSERT_EQ(b.left.size(), static_cast<std::size_t>(n));
    ASSERT_EQ(b.right.size(), static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      // Counter-clockwise the inner ring is on the left, clockwise the outer one.
      const Eigen::Vector2d left = cones[static_cast<std::size_t>(2 * i + (ccw ? 0 : 1))].position;
      const Eigen::Vector2d right = cones[static_cast<std::size_t>(2 * i + (ccw ? 1 : 0))].position;
      EXPECT_EQ(b.left[static_cast<std::size_t>(i)], left) << i << (ccw ? " ccw" : " cw");
      EXPECT_EQ(b.right[static_cast<std::size_t>(i)], right) << i << (ccw ? " ccw" : " cw");
    }
  }
}

TEST(GatePathBoundaries, PointsThatAreNoGateAndBadIndicesAddNothing) {
  std::vector<Coned> cones(2);
  cones[0].position = Eigen::Vector2d(0.0, 1.5);
  cones[1].position = Eigen::Vector2d(0.0, -1.5);
  std::vector<Gate> gates(1);
  gates[0].a = 0, gates[0].b = 7;  // b out of range
  const std::vector<PathPoint> path{PathPoint{Eigen::Vector2d(-1, 0), kStartPoint, 0.0},
                                    PathPoint{Eigen::Vector2d(0, 0), 0, 0.0},
                                    PathPoint{Eigen::Vector2d(1, 0), kOneBoundaryPoint, 0.0},
                                    PathPoint{Eigen::Vector2d(2, 0), 5, 0.0}};
  const GatePathBoundaries b = gate_path_boundaries(path, gates, cones);
  EXPECT_TRUE(b.left.empty());
  EXPECT_TRUE(b.right.empty());
}

}  // namespace
}  // namespace fsd::planning
