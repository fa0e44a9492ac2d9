// SPDX-License-Identifier: MIT
// control::swept_path against a brute-force footprint: the car's outline, sampled densely
// and swept around the corner, must cover a band centred on the lane centre.
#include "fsd/control/swept_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace {

using fsd::control::swept_path;
using fsd::control::swept_path_inset_m;
using V = Eigen::Vector2d;

/// Innermost and outermost radius of the car's rectangular outline when its rear axle
/// drives a circle of radius `rear_radius` about the origin (kinematic: the heading is
/// the circle's tangent). The outline is sampled every millimetre.
std::pair<double, double> swept_band(double rear_radius, const fsd::VehicleParams& car) {
  const double front = car.wheelbase_m() + car.front_overhang_m, rear = -car.rear_overhang_m;
  const double half = 0.5 * car.overall_width_m;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  const auto visit = [&](double x, double y) {
    // Car frame: x forward, y left, the turn's centre at (0, rear_radius) on the left.
    const double r = std::hypot(x, rear_radius - y);
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  };
  for (double x = rear; x <= front + 1e-12; x += 1e-3) {
    visit(x, half);
    visit(x, -half);
  }
  for (double y = -half; y <= half + 1e-12; y += 1e-3) {
    visit(rear, y);
    visit(front, y);
  }
  return {lo, hi};
}

TEST(SweptPath, TheInsetCentresTheCarsSweptBandOnTheLaneCentre) {
  const fsd::VehicleParams car;
  for (double lane_radius : {2.7, 4.0, 7.5, 10.0, 25.0}) {
    const double inset = swept_path_inset_m(lane_radius, car);
    const auto [lo, hi] = swept_band(lane_radius - inset, car);
    EXPECT_NEAR(0.5 * (lo + hi), lane_radius, 2e-3) << "lane radius " << lane_radius;
    // Without the inset the band sits outward by about the inset: the outer front corner
    // is where the cones get hit.
    const auto [lo0, hi0] = swept_band(lane_radius, car);
    EXPECT_NEAR(0.5 * (lo0 + hi0) - lane_radius, inset, 0.1 * inset + 2e-3);
  }
  // comp_2021's hairpins (lane centre ~2.7 m): about a third of a metre.
  EXPECT_NEAR(swept_path_inset_m(2.7, car), 0.316, 0.005);
}

TEST(SweptPath, TheInsetIsCappedAndZeroOnAStraight) {
  const fsd::VehicleParams car;
  EXPECT_DOUBLE_EQ(swept_path_inset_m(0.2, car), 0.1);  // half the radius at most
  EXPECT_EQ(swept_path_inset_m(std::numeric_limits<double>::infinity(), car), 0.0);
  EXPECT_EQ(swept_path_inset_m(std::nan(""), car), 0.0);
  EXPECT_EQ(swept_path_inset_m(-3.0, car), 0.0);
  EXPECT_GT(swept_path_inset_m(10.0, car), swept_path_inset_m(20.0, car));
}

TEST(SweptPath, PointsOnACircleMoveInwardByTheInsetInEitherDirection) {
  const fsd::VehicleParams car;
  const double radius = 6.0;
  for (double dir : {1.0, -1.0}) {  // counter-clockwise (left turn), clockwise (right turn)
    std::vector<V> lane, out(9);
    for (int k = 0; k < 9; ++k) {
      const double a = dir * k * 0.4;
      lane.emplace_back(radius * std::cos(a), radius * std::sin(a));
    }
    swept_path(lane, out, car);
    EXPECT_EQ(out.front(), lane.front());
    EXPECT_EQ(out.back(), lane.back());
    for (std::size_t i = 1; i + 1 < lane.size(); ++i)
      EXPECT_NEAR(out[i].norm(), radius - swept_path_inset_m(radius, car), 1e-9) << "dir " << dir << " i " << i;
    // A fraction of the inset (the stack's pure pursuit uses 0.7), and 0: the lane itself.
    swept_path(lane, out, car, 0.7);
    for (std::size_t i = 1; i + 1 < lane.size(); ++i)
      EXPECT_NEAR(out[i].norm(), radius - 0.7 * swept_path_inset_m(radius, car), 1e-9);
    swept_path(lane, out, car, 0.0);
    EXPECT_EQ(out, lane);
  }
}

TEST(SweptPath, AStraightAndAMismatchedOutputStayUntouched) {
  const fsd::VehicleParams car;
  const std::vector<V> lane{V(0, 0), V(2, 0), V(4, 0), V(6, 0)};
  std::vector<V> out(4, V(9, 9));
  swept_path(lane, out, car);
  EXPECT_EQ(out, lane);
  std::vector<V> small(3, V(9, 9));
  swept_path(lane, small, car);
  EXPECT_EQ(small, std::vector<V>(3, V(9, 9)));
  // Repeated points (a zero-length segment) are left where they are.
  const std::vector<V> doubled{V(0, 0), V(1, 1), V(1, 1), V(2, 0)};
  std::vector<V> o2(4);
  swept_path(doubled, o2, car);
  EXPECT_EQ(o2, doubled);
}

}  // namespace
