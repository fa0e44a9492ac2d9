// SPDX-License-Identifier: MIT
#include "fsd/core/menger_curvature.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace fsd {
namespace {

// Three points on a circle of radius R give 1/R, signed by the turn direction, wherever
// they lie on it and however far apart.
TEST(MengerCurvature, ThreePointsOnACircleGiveOneOverTheRadius) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(0.5, 200.0), angle(0.0, 2.0 * std::numbers::pi), step(0.01, 1.5),
      centre(-100.0, 100.0);
  for (int k = 0; k < 1000; ++k) {
    const double r = radius(rng), a0 = angle(rng), d1 = step(rng), d2 = step(rng);
    const Eigen::Vector2d c(centre(rng), centre(rng));
    const auto on = [&](double a) { return Eigen::Vector2d(c + r * Eigen::Vector2d(std::cos(a), std::sin(a))); };
    const Eigen::Vector2d p0 = on(a0), p1 = on(a0 + d1), p2 = on(a0 + d1 + d2);
    EXPECT_NEAR(menger_curvature(p0, p1, p2), 1.0 / r, 1e-9 / r + 1e-10) << r;  // counter-clockwise: left
    EXPECT_NEAR(menger_curvature(p2, p1, p0), -1.0 / r, 1e-9 / r + 1e-10) << r;
  }
}

TEST(MengerCurvature, CollinearAndCoincidentPointsGiveZero) {
  const Eigen::Vector2d a(1.0, 2.0), b(3.0, 3.0), c(7.0, 5.0);
  EXPECT_EQ(menger_curvature(a, b, c), 0.0);
  EXPECT_EQ(menger_curvature(a, a, c), 0.0);
  EXPECT_EQ(menger_curvature(a, b, a), 0.0);
  // Points a tenth of a millimetre apart: below the 1e-9 m^3 floor, not a huge curvature.
  EXPECT_EQ(menger_curvature(a, a + Eigen::Vector2d(1e-4, 0.0), a + Eigen::Vector2d(0.0, 1e-4)), 0.0);
  // A right angle over 1 m legs: the circle through them has the hypotenuse as diameter.
  EXPECT_NEAR(menger_curvature({0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}), 2.0 / std::sqrt(2.0), 1e-12);
}

}  // namespace
}  // namespace fsd
