// SPDX-License-Identifier: MIT
// Derived start pose: behind the big orange start line (the first line along
// the lane when the layout also marks a finish), facing along the lane with
// blue on the left; at the first blue cone's gate without big orange cones.
#include "fsd/core/start_pose.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cone_at.hpp"

namespace {

using fsd::ConeColor;

constexpr auto cone = fsd::testing::cone_at;

/// A straight lane driven along -x (so its left, the blue side, is -y), cones
/// every 5 m from x = 0 to x = -80.
fsd::Track lane_along_minus_x() {
  fsd::Track t;
  for (int i = 0; i <= 16; ++i) {
    t.add(cone(-5.0 * i, -2.0, ConeColor::blue));
    t.add(cone(-5.0 * i, 2.0, ConeColor::yellow));
  }
  return t;
}

TEST(StartPose, BehindTheStartLineFacingAlongTheLane) {
  fsd::Track t = lane_along_minus_x();
  for (double x : {-10.3, -9.7})  // start line at x = -10 (two cones per side)
    for (double y : {-2.0, 2.0}) t.add(cone(x, y, ConeColor::orange_big));
  const auto p = fsd::derive_start_pose(t);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->pose.x, -10.0 + 0.3, 1e-12);
  EXPECT_NEAR(p->pose.y, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(p->pose.yaw), std::numbers::pi, 1e-12);
  EXPECT_NE(p->how.find("behind the start line"), std::string::npos) << p->how;
}

TEST(StartPose, TheStartLineIsTheFirstAlongTheLaneNotTheFinish) {
  fsd::Track t = lane_along_minus_x();
  for (double lx : {-75.0, -5.0})  // finish listed first
    for (double dx : {-0.3, 0.3})
      for (double y : {-2.0, 2.0}) t.add(cone(lx + dx, y, ConeColor::orange_big));
  const auto p = fsd::derive_start_pose(t);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->pose.x, -5.0 + 0.3, 1e-12);
}

TEST(StartPose, WithoutBigOrangeConesAtTheFirstBlueConesGate) {
  fsd::Track t = lane_along_minus_x();
  std::rotate(t.of(ConeColor::blue).begin(), t.of(ConeColor::blue).begin() + 4, t.of(ConeColor::blue).end());
  const auto p = fsd::derive_start_pose(t);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->pose.x, -20.0, 1e-12);
  EXPECT_NEAR(p->pose.y, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(p->pose.yaw), std::numbers::pi, 1e-12);
  EXPECT_NE(p->how.find("gate of the first blue cone"), std::string::npos);
}

TEST(StartPose, NoneWithoutBothColours) {
  fsd::Track t = lane_along_minus_x();
  t.of(ConeColor::yellow).clear();
  EXPECT_FALSE(fsd::derive_start_pose(t));
}

}  // namespace
