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
