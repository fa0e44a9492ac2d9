// SPDX-License-Identifier: MIT
#include "fsd/perception/camera_model.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "test_camera.hpp"

namespace fsd::perception {
namespace {

TEST(CameraModel, AxesFollowIso8855AndOpenCv) {
  const PinholeCamera c = test::forward_camera();
  const Eigen::Vector2d centre = c.project(Eigen::Vector3d(10.5, 0.0, 1.0));
  EXPECT_NEAR(centre.x(), 960.0, 1e-9);
  EXPECT_NEAR(centre.y(), 600.0, 1e-9);
  EXPECT_LT(c.project(Eigen::Vector3d(10.5, 1.0, 1.0)).x(), 960.0);   // left in the world -> left in the image
  EXPECT_LT(c.project(Eigen::Vector3d(10.5, 0.0, 2.0)).y(), 600.0);   // up -> up
  EXPECT_FALSE(c.in_front(Eigen::Vector3d(0.0, 0.0, 1.0)));
  // Pitched down 10 deg: a ground point straight ahead at h / tan(10 deg) is on the axis.
  const PinholeCamera p = test::forward_camera(0.0, 10.0 * M_PI / 180.0);
  const Eigen::Vector2d g = p.project(Eigen::Vector3d(0.5 + 1.0 / std::tan(10.0 * M_PI / 180.0), 0.0, 0.0));
  EXPECT_NEAR(g.x(), 960.0, 1e-6);
  EXPECT_NEAR(g.y(), 600.0, 1e-6);
}

TEST(CameraModel, DistortionMatchesTheOpenCvFormula) {
  const PinholeCamera c = test::forward_camera();
  const CameraIntrinsics& k = c.intrinsics;
  const double x = 0.3, y = -0.2, r2 = x * x + y * y;
  const double radial = 1 + k.k1 * r2 + k.k2 * r2 * r2 + k.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * k.p1 * x * y + k.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + k.p1 * (r2 + 2 * y * y) + 2 * k.p2 * x * y;
  const Eigen::Vector2d px = c.project_camera(Eigen::Vector3d(x * 4.0, y * 4.0, 4.0));
  EXPECT_NEAR(px.x(), k.fx * xd + k.cx, 1e-9);
  EXPECT_NEAR(px.y(), k.fy * yd + k.cy, 1e-9);
}

TEST(CameraModel, ProjectUnprojectRoundTrip) {
  const PinholeCamera c = test::forward_camera(0.4, 0.05);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d px(u(rng) * 1920.0, u(rng) * 1200.0);
    const double depth = 1.0 + 30.0 * u(rng);
    const Eigen::Vector3d p = c.unproject(px, depth);
    EXPECT_NEAR(c.to_camera(p).z(), depth, 1e-9);
    EXPECT_LT((c.project(p) - px).norm(), 1e-6) << px.transpose();
    const Eigen::Vector3d ray = c.ray(px);
    EXPECT_LT((ray - (p - c.t_vehicle_camera).normalized()).norm(), 1e-9);
  }
}

TEST(CameraModel, JetDerivativesMatchNumericDifferences) {
  using Jet = ceres::Jet<double, 3>;
  const PinholeCamera c = test::forward_camera(-0.3, 0.02);
  const Eigen::Vector3d p(8.0, -3.0, 0.2);
  const Eigen::Matrix<Jet, 3, 1> pj(Jet(p.x(), 0), Jet(p.y(), 1), Jet(p.z(), 2));
  const Eigen::Matrix<Jet, 2, 1> q = c.project(pj);
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d dp = Eigen::Vector3d::Zero();
    dp[j] = h;
    const Eigen::Vector2d num = (c.project(Eigen::Vector3d(p + dp)) - c.project(Eigen::Vector3d(p - dp))) / (2 * h);
    EXPECT_NEAR(q.x().v[j], num.x(), 1e-4);
    EXPECT_NEAR(q.y().v[j], num.y(), 1e-4);
  }
  EXPECT_NEAR(q.x().a, c.project(p).x(), 1e-12);
}

TEST(CameraModel, ValidRejectsImpossibleCalibration) {
  PinholeCamera c = test::forward_camera();
  std::string why;
  EXPECT_TRUE(c.valid(&why));
  c.intrinsics.fx = -1.0;
  EXPECT_FALSE(c.valid(&why));
  EXPECT_FALSE(why.empty());
  c = test::forward_camera();
  c.intrinsics.k1 = NAN;
  EXPECT_FALSE(c.valid());
  c = test::forward_camera();
  c.R_vehicle_camera(0, 0) += 0.1;
  EXPECT_FALSE(c.valid());
}

}  // namespace
}  // namespace fsd::perception
