// SPDX-License-Identifier: MIT
// Geometry plausibility rules: each rule refuses what it must (the message
// starts with the rule id and names the element), and accepts the boundary value.
#include "fsd/core/geometry_checks.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

namespace {

using fsd::ConeColor;
using fsd::GeometryLimits;
using fsd::Track;

Track two_cones(double x) {
  Track t;
  fsd::Coned a, b;
  a.color = b.color = ConeColor::blue;
  a.position = {0.0, 0.0};
  b.position = {x, 1.0};
  t.add(a);
  t.add(b);
  return t;
}

void expect_rule(const fsd::Status& s, const char* rule, const char* also) {
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind(rule, 0), 0u) << s.message();
  EXPECT_NE(s.message().find(also), std::string::npos) << s.message();
}

TEST(GeometryChecks, ExtentAndFiniteNameTheElementAndTheLimit) {
  const GeometryLimits limits;
  EXPECT_TRUE(fsd::check_track_coordinates(two_cones(10'000.0), limits).ok());  // on the limit
  expect_rule(fsd::check_track_coordinates(two_cones(1682000000.0), limits), "extent: ",
              "blue cone 1 x = 1682000000 m is outside +-10000 m");
  expect_rule(fsd::check_track_coordinates(two_cones(1e308), limits), "extent: ", "blue cone 1 x");
  expect_rule(fsd::check_track_coordinates(two_cones(std::numeric_limits<double>::quiet_NaN()), limits),
              "finite: ", "blue cone 1 x is not finite");
  Track t = two_cones(1.0);
  t.start.yaw = std::numeric_limits<double>::infinity();
  expect_rule(fsd::check_track_coordinates(t, limits), "finite: ", "start pose yaw");
  t = two_cones(1.0);
  t.centerline = std::vector<fsd::CenterlinePoint>{{0, 0, 1, 1}, {0, -2e4, 1, 1}};
  expect_rule(fsd::check_track_coordinates(t, limits), "extent: ", "centerline point 1 y");
  t = two_cones(1.0);
  t.timekeeping.push_back({{0, 0}, {-3e4, 0}});
  expect_rule(fsd::check_track_coordinates(t, limits), "extent: ", "timekeeping line 0 x");
}

TEST(GeometryChecks, ConeCount) {
  GeometryLimits limits;
  limits.max_cones = 2;
  EXPECT_TRUE(fsd::check_track_coordinates(two_cones(1.0), limits).ok());
  limits.max_cones = 1;
  expect_rule(fsd::check_track_coordinates(two_cones(1.0), limits), "cone_count: ", "the track has 2");
  EXPECT_NE(fsd::cone_count_violation(3, limits).find("more than 1 cones"), std::string::npos);
  EXPECT_EQ(fsd::simulation_geometry_limits().max_cones, 20'000u);
}

TEST(GeometryChecks, DistinctPoints) {
  const GeometryLimits limits;
  const std::vector<Eigen::Vector2d> same(80, Eigen::Vector2d(5.0, 5.0));
  expect_rule(fsd::check_distinct_points(same, "left (blue) boundary", limits), "distinct_points: ",
              "left (blue) boundary has 1 distinct point (80 cones within 0.1 m of (5.00, 5.00))");
  expect_rule(fsd::check_distinct_points({}, "b", limits), "distinct_points: ", "b has no points");
  std::vector<Eigen::Vector2d> two = same;
  two.back() = {5.0, 5.2};
  EXPECT_TRUE(fsd::check_distinct_points(two, "b", limits).ok());
}

TEST(GeometryChecks, SegmentAndPathLength) {
  const GeometryLimits limits;
  const std::vector<Eigen::Vector2d> square{{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  EXPECT_TRUE(fsd::check_polyline(square, true, "b", limits).ok());  // 100 m segments: on the limit
  const std::vector<Eigen::Vector2d> outlier{{0, 0}, {5, 0}, {9000, 9000}, {10, 0}};
  expect_rule(fsd::check_polyline(outlier, false, "left (blue) boundary", limits), "segment_length: ",
              "between (5.00, 0.00) and (9000.00, 9000.00) > 100 m");
  // The closing segment counts on a closed polyline only.
  const std::vector<Eigen::Vector2d> line{{0, 0}, {50, 0}, {100, 0}, {150, 0}};
  EXPECT_TRUE(fsd::check_polyline(line, false, "b", limits).ok());
  expect_rule(fsd::check_polyline(line, true, "b", limits), "segment_length: ", "150 m between");
  std::vector<Eigen::Vector2d> zigzag;
  for (int i = 0; i < 300; ++i) zigzag.emplace_back(i % 2 == 0 ? 0.0 : 90.0, 0.0);  // 299 x 90 m
  expect_rule(fsd::check_polyline(zigzag, false, "c", limits), "path_length: ", "c is 26910 m long > 20000 m");
}

TEST(GeometryChecks, SampleCount) {
  GeometryLimits limits;
  limits.max_samples = 1001;
  EXPECT_TRUE(fsd::check_sample_count(500.0, 0.5, "b", limits).ok());
  expect_rule(fsd::check_sample_count(501.0, 0.5, "b", limits), "sample_count: ", "more than 1001 samples");
  expect_rule(fsd::check_sample_count(std::numeric_limits<double>::infinity(), 0.5, "b", limits), "sample_count: ", "b");
}

TEST(GeometryChecks, LimitsValidation) {
  std::string why;
  EXPECT_TRUE(GeometryLimits{}.valid(&why));
  GeometryLimits l;
  l.max_abs_coordinate_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(l.valid(&why));
  EXPECT_NE(why.find("max_abs_coordinate_m"), std::string::npos);
  l = {};
  l.max_samples = 2;
  EXPECT_FALSE(l.valid(&why));
  EXPECT_NE(why.find("max_samples"), std::string::npos);
}

}  // namespace
