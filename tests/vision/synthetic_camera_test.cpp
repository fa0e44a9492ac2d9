// SPDX-License-Identifier: MIT
#include "fsd/vision/synthetic_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fsd/perception/cone_projection.hpp"

#include "vision_test_util.hpp"

namespace fsd::vision {
namespace {

TEST(SyntheticCamera, RendersConesStripesAndDepth) {
  SyntheticCameraOptions o;
  o.pixel_noise_sigma = 0.0;
  o.depth_sigma_at_20m_m = 0.0;
  const auto cam = test::near_camera(0.0, 0.5);
  SyntheticCamera sc = SyntheticCamera::create(cam, o).value();
  const std::vector<SceneCone> cones{{ConeColor::blue, {6.0, 1.0, 0.0}}, {ConeColor::yellow, {8.0, -1.5, 0.0}},
                                     {ConeColor::orange_big, {10.0, 3.0, 0.0}}, {ConeColor::blue, {-3.0, 0.0, 0.0}}};
  SyntheticFrame f;
  ASSERT_TRUE(sc.render(cones, f).ok());
  ASSERT_EQ(f.image.type(), CV_8UC3);
  ASSERT_EQ(f.depth.type(), CV_32FC1);
  ASSERT_EQ(f.truth.size(), 3u);  // the cone behind the camera is not visible
  EXPECT_EQ(f.truth_cone, (std::vector<std::size_t>{0, 1, 2}));
  for (std::size_t i = 0; i < f.truth.size(); ++i) {
    const perception::Detection& d = f.truth[i];
    const SceneCone& c = cones[f.truth_cone[i]];
    // Body colour just below the tip, stripe colour in the stripe's middle.
    const auto& model = perception::ConeKeypointModel::of(perception::cone_size(c.colour));
    const Eigen::Vector2d tip = d.keypoints[0];
    const Eigen::Vector2d in_stripe = 0.25 * (d.keypoints[1] + d.keypoints[2] + d.keypoints[3] + d.keypoints[4]);
    const Eigen::Vector2d below_tip = tip + 0.25 * (in_stripe - tip);
    const auto px = [&](const Eigen::Vector2d& p) { return f.image.at<cv::Vec3b>(static_cast<int>(p.y()), static_cast<int>(p.x())); };
    const cv::Scalar body = SyntheticCamera::body_colour(c.colour), stripe = SyntheticCamera::stripe_colour(c.colour);
    EXPECT_EQ(px(below_tip), cv::Vec3b(static_cast<uchar>(body[0]), static_cast<uchar>(body[1]), static_cast<uchar>(body[2])));
    EXPECT_EQ(px(in_stripe), cv::Vec3b(static_cast<uchar>(stripe[0]), static_cast<uchar>(stripe[1]), static_cast<uchar>(stripe[2])));
    // Depth at the box midpoint is the cone's facing surface.
    const Eigen::Vector2d mid = d.box.center();
    EXPECT_NEAR(f.depth.at<float>(static_cast<int>(mid.y()), static_cast<int>(mid.x())),
                perception::cone_depth(cam, c.colour, c.base), 0.02);
    EXPECT_EQ(model.count, d.valid_keypoints());
  }
  // Sky has no depth, the ground below the horizon does.
  EXPECT_TRUE(std::isnan(f.depth.at<float>(2, 2)));
  EXPECT_TRUE(std::isfinite(f.depth.at<float>(f.depth.rows - 2, 2)));
}

TEST(SyntheticCamera, DepthNoiseFollowsTheStereoModel) {
  SyntheticCameraOptions o;
  o.pixel_noise_sigma = 0.0;
  o.depth_pixel_fraction = 0.0;  // all correlated: one offset per cone
  const auto cam = test::near_camera(0.0, 0.5);
  SyntheticCamera sc = SyntheticCamera::create(cam, o).value();
  double sum2 = 0.0;
  int n = 0;
  SyntheticFrame f;
  for (int i = 0; i < 150; ++i) {
    const std::vector<SceneCone> cones{{ConeColor::blue, {20.5, 0.0, 0.0}}};
    ASSERT_TRUE(sc.render(cones, f).ok());
    const Eigen::Vector2d mid = f.truth[0].box.center();
    const double e = f.depth.at<float>(static_cast<int>(mid.y()), static_cast<int>(mid.x())) -
                     perception::cone_depth(cam, ConeColor::blue, cones[0].base);
    sum2 += e * e;
    ++n;
  }
  const double z = perception::cone_depth(cam, ConeColor::blue, {20.5, 0.0, 0.0});
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.4 * (z / 20) * (z / 20), 0.06);
}

TEST(SyntheticCamera, BadInputGivesAStatus) {
  auto cam = test::near_camera(0.0, 0.25);
  SyntheticCamera sc = SyntheticCamera::create(cam).value();
  SyntheticFrame f;
  const std::vector<SceneCone> bad{{ConeColor::blue, {NAN, 0.0, 0.0}}};
  EXPECT_EQ(sc.render(bad, f).code(), StatusCode::invalid_argument);
  EXPECT_TRUE(sc.render({}, f).ok());
  EXPECT_TRUE(f.truth.empty());
  cam.intrinsics.fx = 0.0;
  const auto broken = SyntheticCamera::create(cam);  // refused at construction, naming the field
  ASSERT_FALSE(broken);
  EXPECT_EQ(broken.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(broken.error().message().find("camera"), std::string::npos) << broken.error().message();
  SyntheticCameraOptions no_depth;
  no_depth.max_depth_m = 0.0;
  const auto refused = SyntheticCamera::create(test::near_camera(0.0, 0.25), no_depth);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message().find("max_depth_m"), std::string::npos) << refused.error().message();
}

}  // namespace
}  // namespace fsd::vision
