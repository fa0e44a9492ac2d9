// SPDX-License-Identifier: MIT
// Duplicate cones: same class within the distance are one cone (the first
// listed is kept); different classes and cones just outside it are not.
#include "fsd/core/duplicate_cones.hpp"

#include <gtest/gtest.h>

#include "cone_at.hpp"

namespace {

using fsd::ConeColor;

constexpr auto cone = fsd::testing::cone_at;

TEST(DuplicateCones, FindsRepeatsOfTheSameClassOnly) {
  fsd::Track t;
  t.add(cone(0, 0, ConeColor::blue));
  t.add(cone(5, 0, ConeColor::blue));
  t.add(cone(0.05, 0.05, ConeColor::blue));   // repeats blue 0 (0.07 m)
  t.add(cone(5.2, 0, ConeColor::blue));       // 0.2 m from blue 1: a real cone
  t.add(cone(0, 0, ConeColor::yellow));       // another class at the same place
  t.add(cone(5, 0, ConeColor::blue));         // repeats blue 1
  const auto d = fsd::find_duplicate_cones(t, 0.1);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].color, ConeColor::blue);
  EXPECT_EQ(d[0].index, 2u);
  EXPECT_EQ(d[0].original, 0u);
  EXPECT_EQ(d[1].index, 4u);
  EXPECT_EQ(d[1].original, 1u);
  fsd::Track merged = t;
  EXPECT_EQ(fsd::merge_duplicate_cones(merged, 0.1), 2u);
  ASSERT_EQ(merged.count(ConeColor::blue), 3u);
  EXPECT_EQ(merged.of(ConeColor::blue)[2].position, Eigen::Vector2d(5.2, 0));
  EXPECT_EQ(merged.count(ConeColor::yellow), 1u);
}

TEST(DuplicateCones, ManyConesAtOnePointBecomeOne) {
  fsd::Track t;
  for (int i = 0; i < 5000; ++i) t.add(cone(3, 4, ConeColor::yellow));
  EXPECT_EQ(fsd::merge_duplicate_cones(t, 0.1), 4999u);
  EXPECT_EQ(t.count(ConeColor::yellow), 1u);
}

}  // namespace
