// SPDX-License-Identifier: MIT
#include "fsd/perception/cone_fitter.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "fsd/perception/cone_projection.hpp"
#include "test_camera.hpp"

namespace fsd::perception {
namespace {

Detection noisy(Detection d, double sigma_px, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma_px);
  for (auto& k : d.keypoints) k += Eigen::Vector2d(n(rng), n(rng));
  return d;
}

TEST(ConeFitter, ExactDataIsRecoveredInEveryMode) {
  const PinholeCamera cam = test::forward_camera();
  const ConeFitter fitter = ConeFitter::create(cam).value();
  for (ConeColor colour : {ConeColor::blue, ConeColor::orange_big}) {
    const Eigen::Vector3d truth(12.0, 2.5, 0.0);
    const auto det = project_cone(cam, colour, truth);
    ASSERT_TRUE(det.has_value());
    const double depth = cone_depth(cam, colour, truth);
    const ConeFit both = fitter.fit(*det, cone_size(colour), depth);
    ASSERT_TRUE(both.status.ok()) << both.status.to_string();
    EXPECT_EQ(both.mode, ConeFitMode::keypoints_and_depth);
    EXPECT_EQ(both.keypoints_used, ConeKeypointModel::of(cone_size(colour)).count);
    EXPECT_LT((both.position - truth).norm(), 1e-4);
    const ConeFit mono = fitter.fit(*det, cone_size(colour));
    ASSERT_TRUE(mono.status.ok());
    EXPECT_EQ(mono.mode, ConeFitMode::mono);
    EXPECT_LT((mono.position - truth).norm(), 1e-4);
    Detection box_only = *det;
    box_only.keypoint_valid.fill(false);
    const ConeFit depth_only = fitter.fit(box_only, cone_size(colour), depth);
    ASSERT_TRUE(depth_only.status.ok());
    EXPECT_EQ(depth_only.mode, ConeFitMode::depth_only);
    // The box centre is not exactly the projected mid-height point: a few cm.
    EXPECT_LT((depth_only.position - truth).norm(), 0.1);
    // Covariances: depth makes the range more certain than mono does.
    const Eigen::Vector2d along = truth.head<2>().normalized();
    EXPECT_LT(along.dot(both.covariance.topLeftCorner<2, 2>() * along),
              along.dot(mono.covariance.topLeftCorner<2, 2>() * along));
  }
}

TEST(ConeFitter, CovarianceMatchesTheScatter) {
  // Keypoint noise as configured and depth noise of 2 % (lambda1 = 2500): the
  // normalised estimation error squared of (x, y) should average about 2.
  const PinholeCamera cam = test::forward_camera();
  const ConeFitter fitter = ConeFitter::create(cam, {}, KeypointNoise(1.5)).value();
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  double nees = 0.0;
  const int trials = 300;
  for (int i = 0; i < trials; ++i) {
    const Eigen::Vector3d truth(14.0, -3.0, 0.0);
    const Detection det = noisy(*project_cone(cam, ConeColor::yellow, truth), 1.5, rng);
    const double depth = cone_depth(cam, ConeColor::yellow, truth);
    const ConeFit f = fitter.fit(det, ConeSize::small, depth * (1.0 + 0.02 * n(rng)));
    ASSERT_TRUE(f.status.ok());
    const Eigen::Vector2d e = (f.position - truth).head<2>();
    nees += e.dot(f.covariance.topLeftCorner<2, 2>().inverse() * e);
  }
  nees /= trials;
  EXPECT_GT(nees, 1.0);
  EXPECT_LT(nees, 3.5);
}

TEST(ConeFitter, FitIsAllocationFree) {
  const PinholeCamera cam = test::forward_camera();
  const ConeFitter fitter = ConeFitter::create(cam).value();
  std::mt19937 rng(2);
  const Detection det = noisy(*project_cone(cam, ConeColor::blue, Eigen::Vector3d(9, 1, 0)), 1.0, rng);
  fsd::testing::AllocationCounter counter;
  const ConeFit f = fitter.fit(det, ConeSize::small, 8.6);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(f.status.ok());
}

TEST(ConeFitter, BadInputGivesAStatus) {
  const PinholeCamera cam = test::forward_camera();
  const ConeFitter fitter = ConeFitter::create(cam).value();
  const Detection good = *project_cone(cam, ConeColor::blue, Eigen::Vector3d(9, 1, 0));
  Detection d = good;
  d.box.x0 = NAN;
  EXPECT_EQ(fitter.fit(d, ConeSize::small, 9.0).status.code(), StatusCode::invalid_argument);
  d = good;
  d.box = {3000, 100, 3050, 160};
  EXPECT_EQ(fitter.fit(d, ConeSize::small, 9.0).status.code(), StatusCode::out_of_range);
  EXPECT_EQ(fitter.fit(good, ConeSize::small, -2.0).status.code(), StatusCode::out_of_range);
  EXPECT_EQ(fitter.fit(good, ConeSize::small, 1e6).status.code(), StatusCode::out_of_range);
  d = good;
  d.keypoint_valid.fill(false);
  EXPECT_EQ(fitter.fit(d, ConeSize::small).status.code(), StatusCode::unavailable);
  // NaN keypoints are skipped, NaN depth means "no depth".
  d = good;
  for (std::size_t i = 0; i < 3; ++i) d.keypoints[i] = Eigen::Vector2d(NAN, NAN);
  const ConeFit f = fitter.fit(d, ConeSize::small, NAN);
  ASSERT_TRUE(f.status.ok());
  EXPECT_EQ(f.keypoints_used, ConeKeypointModel::small().count - 3);
  EXPECT_LT((f.position - Eigen::Vector3d(9, 1, 0)).norm(), 1e-3);
}

// Invalid options, an invalid camera or a keypoint covariance that is no covariance are
// refused when the fitter is made (they used to surface at every fit(), and a singular
// covariance silently became weight 0.5).
TEST(ConeFitter, CreateRefusesWhatCannotFit) {
  const PinholeCamera cam = test::forward_camera();
  ConeFitterOptions bad;
  bad.depth_weight = -1.0;
  auto f = ConeFitter::create(cam, bad);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(f.error().message().find("depth_weight"), std::string::npos) << f.error().message();
  PinholeCamera broken = cam;
  broken.intrinsics.fx = 0.0;
  f = ConeFitter::create(broken);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message().find("camera"), std::string::npos) << f.error().message();
  KeypointNoise singular(1.0);
  singular.covariance_px2[3] = Eigen::Matrix2d::Zero();
  f = ConeFitter::create(cam, {}, singular);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message().find("covariance 3"), std::string::npos) << f.error().message();
  KeypointNoise nan_noise(1.0);
  nan_noise.covariance_px2[0](0, 0) = NAN;
  EXPECT_FALSE(ConeFitter::create(cam, {}, KeypointNoise{}, nan_noise));

  // Setters refuse too and leave the fitter as it was: a fit is the same before and after.
  ConeFitter fitter = ConeFitter::create(cam, {}, KeypointNoise(1.5)).value();
  const Detection good = *project_cone(cam, ConeColor::blue, Eigen::Vector3d(9, 1, 0));
  std::mt19937 rng(4);
  const Detection d = noisy(good, 1.5, rng);
  const ConeFit before = fitter.fit(d, ConeSize::small);
  EXPECT_EQ(fitter.set_keypoint_noise(ConeSize::small, singular).code(), StatusCode::invalid_argument);
  EXPECT_EQ(fitter.set_camera(broken).code(), StatusCode::invalid_argument);
  const ConeFit after = fitter.fit(d, ConeSize::small);
  ASSERT_TRUE(before.status.ok() && after.status.ok());
  EXPECT_EQ(before.position, after.position);
  EXPECT_EQ(fitter.camera().intrinsics.fx, cam.intrinsics.fx);
}

TEST(ConeKeypointModel, DimensionsFollowTheRules) {
  const ConeKeypointModel& s = ConeKeypointModel::small();
  const ConeKeypointModel& b = ConeKeypointModel::big();
  EXPECT_EQ(s.count, 7u);
  EXPECT_EQ(b.count, 11u);
  EXPECT_DOUBLE_EQ(s.keypoints[0].z_m, 0.325);
  EXPECT_DOUBLE_EQ(b.keypoints[0].z_m, 0.505);
  EXPECT_DOUBLE_EQ(2 * s.geometry.base_half_width_m, 0.228);
  EXPECT_DOUBLE_EQ(2 * b.geometry.base_half_width_m, 0.285);
  // Seen from the origin looking along +x, side +1 is to the right (-y).
  const Eigen::Vector3d p = s.keypoint_position(2, Eigen::Vector3d(10, 0, 0), Eigen::Vector3d::Zero());
  EXPECT_LT(p.y(), 0.0);
  EXPECT_NEAR(p.z(), s.geometry.stripe_z0_m[0], 1e-12);
}

}  // namespace
}  // namespace fsd::perception
