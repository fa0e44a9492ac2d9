// SPDX-License-Identifier: MIT
#include "fsd/perception/ground_plane.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "test_camera.hpp"

namespace fsd::perception {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// n inliers on `plane` (spread over a 20 m x 20 m patch, noise sigma) plus outliers
/// 0.1..3 m above or below it, shuffled.
std::vector<Eigen::Vector3d> cloud(const Plane& plane, std::size_t inliers, std::size_t outliers, double sigma,
                                   std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::normal_distribution<double> noise(0.0, sigma);
  const Eigen::Vector3d a = plane.normal.unitOrthogonal(), b = plane.normal.cross(a);
  const Eigen::Vector3d origin = -plane.offset * plane.normal;
  std::vector<Eigen::Vector3d> pts;
  for (std::size_t i = 0; i < inliers; ++i)
    pts.push_back(origin + u(rng) * a + u(rng) * b + noise(rng) * plane.normal);
  for (std::size_t i = 0; i < outliers; ++i)
    pts.push_back(origin + u(rng) * a + u(rng) * b +
                  (i % 2 ? 1.0 : -1.0) * (0.1 + 0.145 * (u(rng) + 10.0)) * plane.normal);
  std::shuffle(pts.begin(), pts.end(), rng);
  return pts;
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0));
}

TEST(GroundPlane, RecoversAKnownPlaneWith40PercentOutliers) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    const Plane truth{Eigen::Vector3d(0.05, -0.99, 0.1).normalized(), 1.2};
    const auto pts = cloud(truth, 6000, 4000, 0.01, seed);
    GroundPlaneOptions o;
    o.seed = seed;
    const GroundPlaneResult r = fit_ground_plane(pts, o);
    ASSERT_TRUE(r.status.ok()) << r.status.to_string();
    EXPECT_LT(angle_between(r.plane.normal, truth.normal), 0.2 * kDeg);
    // Same orientation as the truth (towards the origin side), so offsets compare.
    EXPECT_GT(r.plane.normal.dot(truth.normal), 0.0);
    EXPECT_NEAR(r.plane.offset, truth.offset, 0.01);
    EXPECT_GE(r.inliers, 5800u);
    EXPECT_LE(r.inliers, 6300u);
    EXPECT_NEAR(r.rms_m, 0.01, 0.003);
  }
}

TEST(GroundPlane, PriorRejectsAWallThatHasMorePoints) {
  // 3000 ground points (z = 0, normal up) and a 5000-point wall x = 8.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng), u(rng), 0.0);
  for (int i = 0; i < 5000; ++i) pts.emplace_back(8.0, u(rng), 0.2 * u(rng) + 3.0);
  GroundPlaneOptions o;
  o.min_inlier_fraction = 0.2;
  EXPECT_GT(angle_between(fit_ground_plane(pts, o).plane.normal, Eigen::Vector3d::UnitZ()), 80.0 * kDeg);
  o.prior_normal = Eigen::Vector3d::UnitZ();
  const GroundPlaneResult r = fit_ground_plane(pts, o);
  ASSERT_TRUE(r.status.ok());
  EXPECT_LT(angle_between(r.plane.normal, Eigen::Vector3d::UnitZ()), 1e-6);
  EXPECT_GT(r.plane.normal.z(), 0.0);
}

TEST(GroundPlane, CameraPoseFromTheGround) {
  // A stereo camera pitched 4 deg down and rolled 1.5 deg at 1.15 m sees the ground.
  PinholeCamera truth = test::forward_camera(0.2, 4.0 * kDeg);
  truth.R_vehicle_camera = camera_to_vehicle_rotation(0.2, 4.0 * kDeg, 1.5 * kDeg);
  truth.t_vehicle_camera = Eigen::Vector3d(0.3, 0.1, 1.15);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  while (pts.size() < 8000) {
    const Eigen::Vector2d px(u(rng) * 1920, 600 + u(rng) * 600);
    const Eigen::Vector3d ray = truth.ray(px);
    if (ray.z() > -0.02) continue;
    const Eigen::Vector3d g = truth.t_vehicle_camera - ray * (truth.t_vehicle_camera.z() / ray.z());
    pts.push_back(truth.to_camera(Eigen::Vector3d(g + Eigen::Vector3d(0, 0, noise(rng)))));
  }
  for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng) * 4 - 2, -u(rng) * 2, 3 + 20 * u(rng));  // cones, cars
  GroundPlaneOptions o;
  o.prior_normal = Eigen::Vector3d(0, -1, 0);  // up in a roughly level OpenCV camera frame
  const GroundPlaneResult r = fit_ground_plane(pts, o);
  ASSERT_TRUE(r.status.ok()) << r.status.to_string();
  PinholeCamera calibrated = truth;
  calibrated.R_vehicle_camera = camera_to_vehicle_rotation(0.2);
  calibrated.t_vehicle_camera.z() = 0.9;
  const auto aligned = align_camera_to_ground(calibrated, r.plane, 0.2);
  ASSERT_TRUE(aligned.has_value());
  EXPECT_NEAR(aligned->t_vehicle_camera.z(), 1.15, 0.01);
  const Eigen::AngleAxisd err(aligned->R_vehicle_camera * truth.R_vehicle_camera.transpose());
  EXPECT_LT(std::abs(err.angle()), 0.2 * kDeg);
}

TEST(GroundPlane, HundredThousandPointsAllocationFree) {
  const Plane truth{Eigen::Vector3d(0.0, 0.0, 1.0), 1.0};
  const auto pts = cloud(truth, 60000, 40000, 0.01, 2);
  fsd::testing::AllocationCounter counter;
  const GroundPlaneResult r = fit_ground_plane(pts);
  EXPECT_EQ(counter.count(), 0u);
  ASSERT_TRUE(r.status.ok());
  EXPECT_NEAR(r.plane.offset, 1.0, 0.01);
}

TEST(GroundPlane, BadCloudsGiveAStatus) {
  std::vector<Eigen::Vector3d> few(10, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(fit_ground_plane(few).status.code(), StatusCode::invalid_argument);
  EXPECT_EQ(fit_ground_plane(std::span<const Eigen::Vector3d>{}).status.code(), StatusCode::invalid_argument);
  std::vector<Eigen::Vector3d> nan(1000, Eigen::Vector3d(NAN, 0, 0));
  EXPECT_FALSE(fit_ground_plane(nan).status.ok());
  // A uniform 3-D blob has no dominant plane.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<Eigen::Vector3d> blob;
  for (int i = 0; i < 5000; ++i) blob.emplace_back(u(rng), u(rng), u(rng));
  EXPECT_EQ(fit_ground_plane(blob).status.code(), StatusCode::not_found);
  // All points identical: every hypothesis is degenerate.
  std::vector<Eigen::Vector3d> same(500, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(fit_ground_plane(same).status.code(), StatusCode::not_found);
  GroundPlaneOptions bad;
  bad.inlier_threshold_m = -1.0;
  EXPECT_EQ(fit_ground_plane(blob, bad).status.code(), StatusCode::invalid_argument);
  EXPECT_FALSE(align_camera_to_ground(test::forward_camera(), Plane{Eigen::Vector3d(NAN, 0, 0), 1.0}, 0.0).has_value());
}

}  // namespace
}  // namespace fsd::perception
