// SPDX-License-Identifier: MIT
#include "fsd/core/pose2.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>

#include "fsd/core/angle.hpp"

namespace {

using fsd::Pose2d;
using Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;

TEST(Angle, WrapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(fsd::wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(fsd::wrap_angle(kPi), -kPi);  // [-pi, pi): +pi maps to -pi
  EXPECT_DOUBLE_EQ(fsd::wrap_angle(-kPi), -kPi);
  EXPECT_NEAR(fsd::wrap_angle(3.0 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(fsd::wrap_angle(-7.5), -7.5 + 2.0 * kPi, 1e-12);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-100.0, 100.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = d(rng);
    const double w = fsd::wrap_angle(a);
    EXPECT_GE(w, -kPi);
    EXPECT_LT(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, 2.0 * kPi), 0.0, 1e-9);
  }
}

TEST(Angle, DifferenceIsShortestSignedArc) {
  EXPECT_NEAR(fsd::angle_diff(kPi - 0.1, -kPi + 0.1), -0.2, 1e-12);
  EXPECT_NEAR(fsd::angle_diff(-kPi + 0.1, kPi - 0.1), 0.2, 1e-12);
  EXPECT_NEAR(fsd::angle_diff(1.0, 0.25), 0.75, 1e-12);
}

TEST(Pose2, TransformMatchesRotationMatrix) {
  const Pose2d p{1.0, -2.0, 0.7};
  const Vector2d local(3.0, 4.0);
  const Eigen::Rotation2Dd R(0.7);
  const Vector2d expected = R * local + Vector2d(1.0, -2.0);
  EXPECT_TRUE(p.transform(local).isApprox(expected, 1e-14));
  EXPECT_TRUE(p.inverse_transform(expected).isApprox(local, 1e-14));
}

TEST(Pose2, ComposeWithInverseIsIdentity) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-10.0, 10.0);
  for (int i = 0; i < 100; ++i) {
    const Pose2d p{d(rng), d(rng), fsd::wrap_angle(d(rng))};
    const Pose2d id = p * p.inverse();
    EXPECT_NEAR(id.x, 0.0, 1e-12);
    EXPECT_NEAR(id.y, 0.0, 1e-12);
    EXPECT_NEAR(id.yaw, 0.0, 1e-12);
    const Pose2d q{d(rng), d(rng), fsd::wrap_angle(d(rng))};
    const Vector2d v(d(rng), d(rng));
    // (p * q) applied to v == p applied to (q applied to v)
    EXPECT_TRUE((p * q).transform(v).isApprox(p.transform(q.transform(v)), 1e-12));
  }
}

TEST(Pose2, FloatAgreesWithDouble) {
  const Pose2d p{1.5, 2.5, -2.0};
  const fsd::Pose2f pf = p.cast<float>();
  const Eigen::Vector2f v = pf.transform(Eigen::Vector2f(0.3f, -0.9f));
  const Vector2d vd = p.transform(Vector2d(0.3, -0.9));
  EXPECT_NEAR(v.x(), vd.x(), 1e-5);
  EXPECT_NEAR(v.y(), vd.y(), 1e-5);
}

}  // namespace
