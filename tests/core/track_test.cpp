// SPDX-License-Identifier: MIT
#include "fsd/core/track.hpp"

#include <gtest/gtest.h>

namespace {

fsd::Coned cone(double x, double y, fsd::ConeColor c) {
  fsd::Coned k;
  k.position = {x, y};
  k.color = c;
  return k;
}

TEST(Track, BoundaryLengthsAndBoundingBoxOfASquare) {
  fsd::Track t;
  for (auto [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}})
    t.add(cone(x, y, fsd::ConeColor::blue));
  t.add(cone(-1.0, 5.0, fsd::ConeColor::orange_big));
  EXPECT_EQ(t.count(fsd::ConeColor::blue), 4u);
  EXPECT_EQ(t.cone_count(), 5u);
  EXPECT_DOUBLE_EQ(t.left_length_m(), 30.0);
  t.closed = true;
  EXPECT_DOUBLE_EQ(t.left_length_m(), 40.0);
  const fsd::BoundingBox box = t.bounding_box();
  EXPECT_EQ(box.min, Eigen::Vector2d(-1.0, 0.0));
  EXPECT_EQ(box.max, Eigen::Vector2d(10.0, 10.0));
  EXPECT_TRUE(fsd::Track{}.bounding_box().empty());
}

}  // namespace

namespace {
TEST(Track, LaneWidthRangeIsNearestOppositeCone) {
  fsd::Track t;
  // Straight lane 3 m wide, except one yellow cone pushed out to 5 m.
  for (int i = 0; i < 5; ++i) {
    t.add(cone(5.0 * i, 1.5, fsd::ConeColor::blue));
    t.add(cone(5.0 * i, i == 2 ? -3.5 : -1.5, fsd::ConeColor::yellow));
  }
  const auto [lo, hi] = t.lane_width_range_m();
  EXPECT_DOUBLE_EQ(lo, 3.0);
  EXPECT_DOUBLE_EQ(hi, 5.0);  // that yellow cone's nearest blue is straight across
  EXPECT_EQ(fsd::Track{}.lane_width_range_m(), (std::pair{0.0, 0.0}));
}
}  // namespace
