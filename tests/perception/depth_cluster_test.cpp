// SPDX-License-Identifier: MIT
#include "fsd/perception/depth_cluster.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "fsd/perception/camera_model.hpp"

namespace fsd::perception {
namespace {

/// 80 x 60 depth image: background at 25 m, ground rows below 40 getting nearer,
/// a cone-shaped (triangle) region at 8 m around column 40.
struct Scene {
  int w = 80, h = 60;
  std::vector<float> d;
  Scene() : d(static_cast<std::size_t>(w * h)) {
    std::mt19937 rng(1);
    std::normal_distribution<float> n(0.0f, 0.05f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float v = y < 40 ? 25.0f : 25.0f - 0.8f * static_cast<float>(y - 40);
        const bool cone = y >= 20 && y < 44 && std::abs(x - 40) <= (y - 20) / 3 + 2;
        if (cone) v = 8.0f;
        d[static_cast<std::size_t>(y * w + x)] = v + n(rng);
      }
  }
  DepthImageView view() const { return {d.data(), w, h, static_cast<std::size_t>(w)}; }
};

TEST(DepthCluster, MeanOfTheClusterAtTheBoxMidpoint) {
  Scene s;
  DepthClusterer c;
  const BoundingBox box{30, 18, 51, 46};  // includes background and ground
  const DepthEstimate e = c.estimate(s.view(), box);
  ASSERT_TRUE(e.status.ok()) << e.status.to_string();
  EXPECT_NEAR(e.depth_m, 8.0, 0.02);
  EXPECT_LT(e.spread_m, 0.1);
  EXPECT_LT(e.cluster_size, e.samples);
}

TEST(DepthCluster, InvalidMidpointUsesTheNearestValidPixel) {
  Scene s;
  s.d[static_cast<std::size_t>(32 * s.w + 40)] = NAN;
  s.d[static_cast<std::size_t>(32 * s.w + 41)] = 0.0f;
  DepthClusterer c;
  const DepthEstimate e = c.estimate(s.view(), BoundingBox{30, 18, 52, 46});
  ASSERT_TRUE(e.status.ok());
  EXPECT_NEAR(e.depth_m, 8.0, 0.02);
}

TEST(DepthCluster, LargeBoxesAreSubsampledAndAllocationFree) {
  std::vector<float> big(1920 * 1200, 12.0f);
  DepthClusterer c;
  const DepthImageView v{big.data(), 1920, 1200, 1920};
  fsd::testing::AllocationCounter counter;
  const DepthEstimate e = c.estimate(v, BoundingBox{0, 0, 1920, 1200});
  EXPECT_EQ(counter.count(), 0u);
  ASSERT_TRUE(e.status.ok());
  EXPECT_LE(e.samples, c.options().max_samples + 64);
  EXPECT_NEAR(e.depth_m, 12.0, 1e-5);
}

TEST(DepthCluster, GroundPixelsAreRemovedWithAGroundAlignedCamera) {
  // A level camera 1 m up sees flat ground; a "cone" occupies the box centre. Without
  // the ground filter the ground around the base (no depth gap) joins the cone's cluster.
  PinholeCamera cam;
  cam.intrinsics = {200.0, 200.0, 40.0, 30.0, 0, 0, 0, 0, 0, 80, 60};
  cam.R_vehicle_camera = camera_to_vehicle_rotation(0.0);
  cam.t_vehicle_camera = Eigen::Vector3d(0, 0, 1.0);
  std::vector<float> d(80 * 60, NAN);
  for (int y = 31; y < 60; ++y)
    for (int x = 0; x < 80; ++x) d[static_cast<std::size_t>(y * 80 + x)] = static_cast<float>(1.0 * 200.0 / (y - 30.0));
  // Cone at 8 m: base row 30 + 200/8 = 55, 0.33 m tall -> rows 47..55, columns 36..44.
  for (int y = 47; y <= 55; ++y)
    for (int x = 36; x <= 44; ++x) d[static_cast<std::size_t>(y * 80 + x)] = 8.0f;
  const DepthImageView v{d.data(), 80, 60, 80};
  const BoundingBox box{33, 45, 48, 57};
  DepthClusterer c;
  const DepthEstimate biased = c.estimate(v, box);
  const DepthEstimate filtered = c.estimate(v, box, &cam);
  ASSERT_TRUE(filtered.status.ok()) << filtered.status.to_string();
  EXPECT_NEAR(filtered.depth_m, 8.0, 1e-4);
  ASSERT_TRUE(biased.status.ok());
  EXPECT_GT(biased.cluster_size, filtered.cluster_size + 20);  // ground merged into the cone's cluster
}

TEST(DepthCluster, BadInputGivesAStatus) {
  Scene s;
  DepthClusterer c;
  EXPECT_EQ(c.estimate(DepthImageView{}, BoundingBox{0, 0, 5, 5}).status.code(), StatusCode::invalid_argument);
  EXPECT_EQ(c.estimate(s.view(), BoundingBox{100, 100, 120, 130}).status.code(), StatusCode::out_of_range);
  EXPECT_EQ(c.estimate(s.view(), BoundingBox{-30, -30, -1, -1}).status.code(), StatusCode::out_of_range);
  EXPECT_EQ(c.estimate(s.view(), BoundingBox{10, 10, 5, 20}).status.code(), StatusCode::invalid_argument);
  EXPECT_EQ(c.estimate(s.view(), BoundingBox{NAN, 10, 5, 20}).status.code(), StatusCode::invalid_argument);
  std::vector<float> nan(80 * 60, NAN);
  EXPECT_EQ(c.estimate(DepthImageView{nan.data(), 80, 60, 80}, BoundingBox{10, 10, 30, 30}).status.code(),
            StatusCode::unavailable);
  DepthClusterOptions bad;
  bad.gap_abs_m = 0.0;
  const auto refused = DepthClusterer::create(bad);  // at construction, naming the field
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(refused.error().message().find("gaps"), std::string::npos) << refused.error().message();
}

}  // namespace
}  // namespace fsd::perception
