// SPDX-License-Identifier: MIT
#include "fsd/perception/keypoint_noise.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace fsd::perception {
namespace {

TEST(KeypointNoise, EstimatesPerKeypointCovarianceAndBias) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1000.0);
  std::vector<Detection> annotated, detected;
  // Keypoint i: sigma_x = 1 + i/2, sigma_y = 0.5 + i/4, correlation 0.5; keypoint 6 only 3 samples.
  for (int j = 0; j < 5000; ++j) {
    Detection a, d;
    for (std::size_t i = 0; i < 7; ++i) {
      if (i == 6 && j >= 3) continue;
      a.keypoints[i] = {u(rng), u(rng)};
      const double sx = 1.0 + 0.5 * static_cast<double>(i), sy = 0.5 + 0.25 * static_cast<double>(i);
      const double z1 = n(rng), z2 = n(rng);
      const Eigen::Vector2d e(sx * z1, sy * (0.5 * z1 + std::sqrt(0.75) * z2));
      d.keypoints[i] = a.keypoints[i] + e + Eigen::Vector2d(0.3, -0.2);
      a.keypoint_valid[i] = d.keypoint_valid[i] = true;
    }
    annotated.push_back(a);
    detected.push_back(d);
  }
  const auto est = estimate_keypoint_noise(annotated, detected);
  ASSERT_TRUE(est.has_value());
  for (std::size_t i = 0; i < 6; ++i) {
    const double sx = 1.0 + 0.5 * static_cast<double>(i), sy = 0.5 + 0.25 * static_cast<double>(i);
    EXPECT_NEAR(est->covariance_px2[i](0, 0), sx * sx, 0.06 * sx * sx);
    EXPECT_NEAR(est->covariance_px2[i](1, 1), sy * sy, 0.06 * sy * sy);
    EXPECT_NEAR(est->covariance_px2[i](0, 1), 0.5 * sx * sy, 0.08 * sx * sy);
    EXPECT_NEAR(est->bias_px[i].x(), 0.3, 0.1);
    EXPECT_NEAR(est->bias_px[i].y(), -0.2, 0.1);
    EXPECT_EQ(est->samples[i], 5000u);
  }
  // Too few samples: pooled isotropic variance instead.
  EXPECT_EQ(est->samples[6], 3u);
  EXPECT_NEAR(est->covariance_px2[6](0, 1), 0.0, 1e-12);
  EXPECT_GT(est->covariance_px2[6](0, 0), 1.0);
}

TEST(KeypointNoise, BadInputGivesAStatus) {
  std::vector<Detection> a(3), d(2);
  EXPECT_FALSE(estimate_keypoint_noise(a, d).has_value());
  d.resize(3);
  EXPECT_FALSE(estimate_keypoint_noise(a, d).has_value());  // no valid keypoints
  a[0].keypoint_valid[0] = d[0].keypoint_valid[0] = true;
  d[0].keypoints[0] = Eigen::Vector2d(NAN, 0);
  EXPECT_FALSE(estimate_keypoint_noise(a, d).has_value());
}

}  // namespace
}  // namespace fsd::perception
