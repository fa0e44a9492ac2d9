// SPDX-License-Identifier: MIT
// The simulator's big orange cones at unmarked timekeeping lines (fsd/sim/timing_cones.hpp),
// checked against positions computed by hand on a straight lane.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "fsd/sim/reference_path.hpp"
#include "fsd/sim/timing_cones.hpp"

namespace {

using fsd::Coned;
using fsd::ConeColor;
using fsd::Track;

// A straight lane along +x, 1.5 m to the left and 2.0 m to the right of its centerline.
fsd::sim::ReferencePath straight() {
  std::vector<fsd::CenterlinePoint> pts;
  for (int i = 0; i <= 40; ++i) pts.push_back({static_cast<double>(i), 0.0, 1.5, 2.0});
  return fsd::sim::ReferencePath::create(pts, false).value();
}

Track with_line_at(double x) {
  Track t;
  t.timekeeping.push_back({{x, 3.0}, {x, -3.0}});
  return t;
}

bool has_big_orange_at(const Track& t, double x, double y) {
  const auto& v = t.of(ConeColor::orange_big);
  return std::any_of(v.begin(), v.end(), [&](const Coned& c) { return (c.position - Eigen::Vector2d(x, y)).norm() < 1e-6; });
}

TEST(TimingCones, FourConesBesideTheEdgesBeforeAndAfterTheLine) {
  const auto path = straight();
  Track t = with_line_at(20.0);
  const fsd::sim::TimingConeOptions o;
  EXPECT_EQ(fsd::sim::mark_timing_lines(t, path, o), 4);
  ASSERT_EQ(t.of(ConeColor::orange_big).size(), 4u);
  const double left = 1.5 + o.outside_m, right = -(2.0 + o.outside_m);
  for (double x : {20.0 - o.along_offset_m, 20.0 + o.along_offset_m}) {
    EXPECT_TRUE(has_big_orange_at(t, x, left)) << x;
    EXPECT_TRUE(has_big_orange_at(t, x, right)) << x;
  }
}

TEST(TimingCones, ALineMarkedAlreadyGetsNone) {
  const auto path = straight();
  Track t = with_line_at(20.0);
  Coned marker;
  marker.position = {20.5, 1.5};  // a big orange cone on the left edge, 0.5 m from the line
  marker.color = ConeColor::orange_big;
  t.add(marker);
  EXPECT_EQ(fsd::sim::mark_timing_lines(t, path), 0);
  EXPECT_EQ(t.of(ConeColor::orange_big).size(), 1u);
}

TEST(TimingCones, NoConeIsPlacedOnAConeOfTheFile) {
  const auto path = straight();
  Track t = with_line_at(20.0);
  const fsd::sim::TimingConeOptions o;
  Coned blue;  // a boundary cone where the cone after the line on the left would stand
  blue.position = {20.0 + o.along_offset_m + 0.1, 1.5 + o.outside_m};
  blue.color = ConeColor::blue;
  t.add(blue);
  EXPECT_EQ(fsd::sim::mark_timing_lines(t, path, o), 3);
  EXPECT_FALSE(has_big_orange_at(t, 20.0 + o.along_offset_m, 1.5 + o.outside_m));
  EXPECT_TRUE(has_big_orange_at(t, 20.0 - o.along_offset_m, 1.5 + o.outside_m));
}

}  // namespace
