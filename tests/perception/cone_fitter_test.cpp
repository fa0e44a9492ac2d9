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
  const ConeFitter fitter(cam);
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
  const ConeFitter fitter(cam, {}, KeypointNoise(1.5));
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
  const ConeFitter fitter(cam);
  std::mt19937 rng(2);
  const Detection det = noisy(*project_cone(cam, ConeColor::blue, Eigen::Vector3d(9, 1, 0)), 1.0, rng);
  fsd::testing::AllocationCounter counter;
  const ConeFit f = fitter.fit(det, ConeSize::small, 8.6);
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(f.status.ok());
}

TEST(ConeFitter, BadInputGivesAStatus) {
  const PinholeCamera cam = test::forward_camera();
  const ConeFitter fitter(cam);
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
  ConeFitterOptions bad;
  bad.depth_weight = -1.0;
  EXPECT_EQ(ConeFitter(cam, bad).fit(good, ConeSize::small, 9.0).status.code(), StatusCode::invalid_argument);
  PinholeCamera broken = cam;
  broken.intrinsics.fx = 0.0;
  EXPECT_EQ(ConeFitter(broken).fit(good, ConeSize::small, 9.0).status.code(), StatusCode::invalid_argument);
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
