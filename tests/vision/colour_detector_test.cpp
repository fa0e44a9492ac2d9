// SPDX-License-Identifier: MIT
#include "fsd/vision/colour_detector.hpp"

#include <gtest/gtest.h>

#include "fsd/vision/opencv_views.hpp"
#include "fsd/vision/synthetic_camera.hpp"
#include "vision_test_util.hpp"

namespace fsd::vision {
namespace {

TEST(ColourDetector, FindsRenderedConesWithColourAndKeypoints) {
  const auto cam = test::near_camera(0.0, 0.5);  // 960 x 600
  SyntheticCamera sc = SyntheticCamera::create(cam).value();
  const std::vector<SceneCone> cones{{ConeColor::blue, {5.0, 1.5, 0.0}},   {ConeColor::yellow, {5.0, -1.5, 0.0}},
                                     {ConeColor::blue, {8.0, 1.6, 0.0}},   {ConeColor::yellow, {8.0, -1.4, 0.0}},
                                     {ConeColor::orange_big, {6.5, 3.0, 0.0}}, {ConeColor::orange_small, {7.0, -3.0, 0.0}}};
  SyntheticFrame f;
  ASSERT_TRUE(sc.render(cones, f).ok());
  ColourConeDetector det;
  std::vector<perception::Detection> out;
  ASSERT_TRUE(det.detect(image_view(f.image), out).ok());
  ASSERT_EQ(out.size(), cones.size());
  for (std::size_t i = 0; i < f.truth.size(); ++i) {
    const perception::Detection& t = f.truth[i];
    // The detection whose box centre is nearest.
    const perception::Detection* best = nullptr;
    for (const auto& d : out)
      if (!best || (d.box.center() - t.box.center()).norm() < (best->box.center() - t.box.center()).norm()) best = &d;
    ASSERT_NE(best, nullptr);
    EXPECT_EQ(best->colour(), cones[f.truth_cone[i]].colour) << i;
    EXPECT_LT((best->box.center() - t.box.center()).norm(), 3.0) << i;
    ASSERT_EQ(best->valid_keypoints(), t.valid_keypoints()) << i;
    for (std::size_t k = 0; k < t.valid_keypoints(); ++k)
      EXPECT_LT((best->keypoints[k] - t.keypoints[k]).norm(), 1.5) << "cone " << i << " keypoint " << k;
  }
}

TEST(ColourDetector, NothingInAnEmptyScene) {
  SyntheticCamera sc = SyntheticCamera::create(test::near_camera(0.0, 0.25)).value();
  SyntheticFrame f;
  ASSERT_TRUE(sc.render({}, f).ok());
  ColourConeDetector det;
  std::vector<perception::Detection> out;
  ASSERT_TRUE(det.detect(f.image, out).ok());
  EXPECT_TRUE(out.empty());
}

TEST(ColourDetector, BadInputGivesAStatus) {
  ColourConeDetector det;
  std::vector<perception::Detection> out(3);
  EXPECT_EQ(det.detect(perception::ImageView{}, out).code(), StatusCode::invalid_argument);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(det.detect(cv::Mat(), out).code(), StatusCode::invalid_argument);
  EXPECT_EQ(det.detect(cv::Mat(10, 10, CV_32FC1, cv::Scalar(0)), out).code(), StatusCode::invalid_argument);
  ColourDetectorOptions bad;
  bad.blue = {130, 100};
  const auto refused = ColourConeDetector::create(bad);  // at construction, naming the field
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(refused.error().message().find("hue ranges"), std::string::npos) << refused.error().message();
}

}  // namespace
}  // namespace fsd::vision
