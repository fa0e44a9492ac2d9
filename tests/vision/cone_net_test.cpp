// SPDX-License-Identifier: MIT
// The shipped CenterNet cone model (data/models/cone_centernet.onnx, tools/train/) in
// cv::dnn: same outputs as PyTorch, the expected cones in a rendered frame, none in a
// blank one, and a clear error for a damaged file.
#include <gtest/gtest.h>
#include <opencv2/dnn.hpp>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "source_dir.hpp"
#include "fsd/perception/cone_projection.hpp"
#include "fsd/vision/centernet_detector.hpp"
#include "fsd/vision/opencv_views.hpp"
#include "fsd/vision/synthetic_camera.hpp"
#include "vision_test_util.hpp"

namespace fsd::vision {
namespace {

const std::string kModels = std::string(fsd::testing::source_dir()) + "/data/models/";
const std::string kModel = kModels + "cone_centernet.onnx";

std::vector<char> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

double iou(const perception::BoundingBox& a, const perception::BoundingBox& b) {
  const double w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0), h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  if (w <= 0 || h <= 0) return 0.0;
  return w * h / (a.width() * a.height() + b.width() * b.height() - w * h);
}

// The export (tools/train/train_centernet.py) stores a held-back test image and every
// PyTorch output value for it; cv::dnn must reproduce them.
TEST(ConeNet, CvDnnMatchesThePyTorchReference) {
  std::ifstream idx(kModels + "cone_centernet_reference.txt");
  ASSERT_TRUE(idx) << "missing " << kModels << "cone_centernet_reference.txt";
  std::string word, input_file;
  int h = 0, w = 0, c = 0;
  idx >> word >> input_file >> h >> w >> c;
  ASSERT_EQ(word, "input");
  const std::vector<char> in = read_bytes(kModels + input_file);
  ASSERT_EQ(in.size(), static_cast<std::size_t>(h) * w * c);
  const cv::Mat image(h, w, CV_8UC3, const_cast<char*>(in.data()));
  std::vector<std::string> names;
  std::vector<std::array<int, 3>> shapes;
  while (idx >> word) {
    std::string name;
    std::array<int, 3> s{};
    idx >> name >> s[0] >> s[1] >> s[2];
    names.push_back(name);
    shapes.push_back(s);
  }
  ASSERT_EQ(names.size(), 4u);
  const std::vector<char> ref_bytes = read_bytes(kModels + "cone_centernet_reference_output.f32");
  const auto* ref = reinterpret_cast<const float*>(ref_bytes.data());

  cv::dnn::Net net = cv::dnn::readNetFromONNX(kModel);
  const auto o = cone_net_options();
  net.setInput(cv::dnn::blobFromImage(image, o.scale, cv::Size(o.input_width, o.input_height), cv::Scalar(), o.swap_rb,
                                      false));
  std::vector<cv::Mat> outs;
  net.forward(outs, names);
  std::size_t offset = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const cv::Mat& m = outs[k];
    ASSERT_EQ(m.dims, 4) << names[k];
    ASSERT_EQ(m.size[1], shapes[k][0]) << names[k];
    ASSERT_EQ(m.size[2], shapes[k][1]) << names[k];
    ASSERT_EQ(m.size[3], shapes[k][2]) << names[k];
    const std::size_t n = static_cast<std::size_t>(shapes[k][0]) * shapes[k][1] * shapes[k][2];
    ASSERT_LE((offset + n) * sizeof(float), ref_bytes.size());
    double worst = 0.0;
    const float* p = m.ptr<float>();
    for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(double(p[i]) - double(ref[offset + i])));
    EXPECT_LE(worst, 1e-4) << names[k];
    offset += n;
  }
  EXPECT_EQ(offset * sizeof(float), ref_bytes.size());
}

TEST(ConeNet, RenderedFrameYieldsTheExpectedCones) {
  // Measured on this frame with the shipped model: keypoint error median 0.86 px, max 3.16 px.
  constexpr double kMedianBoundPx = 1.2, kMaxBoundPx = 5.0;
  auto det = CenterNetDetector::load(kModel, cone_net_options());
  ASSERT_TRUE(det.has_value()) << det.error().to_string();
  // fsd-sim's camera: the left near camera at half resolution (960×600).
  SyntheticCameraOptions so;
  so.seed = 3;
  SyntheticCamera cam = SyntheticCamera::create(test::near_camera(27.5 * M_PI / 180.0, 0.5), so).value();
  // Bearings from the camera at least 4° apart, so no cone hides another.
  const std::vector<SceneCone> cones{{ConeColor::blue, {4.0, 2.6, 0}},       {ConeColor::yellow, {5.0, 0.4, 0}},
                                     {ConeColor::orange_big, {6.0, 6.0, 0}}, {ConeColor::blue, {7.0, 2.3, 0}},
                                     {ConeColor::yellow, {8.5, 1.6, 0}},     {ConeColor::orange_small, {11.0, 5.5, 0}},
                                     {ConeColor::blue, {13.0, 8.0, 0}},      {ConeColor::yellow, {12.0, -0.5, 0}}};
  SyntheticFrame f;
  ASSERT_TRUE(cam.render(cones, f).ok());
  ASSERT_EQ(f.truth.size(), cones.size());
  std::vector<perception::Detection> out;
  ASSERT_TRUE((*det)->detect(image_view(f.image), out).ok());
  EXPECT_EQ(out.size(), cones.size());
  std::vector<double> errors;
  for (std::size_t i = 0; i < f.truth.size(); ++i) {
    const perception::Detection* best = nullptr;
    double best_iou = 0.0;
    for (const auto& d : out)
      if (iou(d.box, f.truth[i].box) > best_iou) best_iou = iou(d.box, f.truth[i].box), best = &d;
    ASSERT_NE(best, nullptr) << "cone " << i << " not found";
    EXPECT_GE(best_iou, 0.5) << "cone " << i;
    EXPECT_EQ(best->colour(), cones[f.truth_cone[i]].colour) << "cone " << i;
    // Keypoints of the model's size only.
    const std::size_t n = perception::ConeKeypointModel::of(perception::cone_size(best->colour())).count;
    EXPECT_EQ(best->valid_keypoints(), n) << "cone " << i;
    for (std::size_t k = 0; k < n; ++k) errors.push_back((best->keypoints[k] - f.truth[i].keypoints[k]).norm());
  }
  // Keypoint error at 960×600 (the held-back figures are scaled to 1920×1200, twice these).
  ASSERT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  EXPECT_LE(errors[errors.size() / 2], kMedianBoundPx);
  EXPECT_LE(errors.back(), kMaxBoundPx);
}

TEST(ConeNet, BlankFramesYieldNoCones) {
  auto det = CenterNetDetector::load(kModel, cone_net_options());
  ASSERT_TRUE(det.has_value()) << det.error().to_string();
  SyntheticCamera cam = SyntheticCamera::create(test::near_camera(-27.5 * M_PI / 180.0, 0.5)).value();
  SyntheticFrame f;
  ASSERT_TRUE(cam.render({}, f).ok());
  std::vector<perception::Detection> out;
  ASSERT_TRUE((*det)->detect(image_view(f.image), out).ok());
  EXPECT_TRUE(out.empty()) << out.size() << " detections on an empty track";
  const cv::Mat grey(600, 960, CV_8UC3, cv::Scalar(128, 128, 128));
  ASSERT_TRUE((*det)->detect(image_view(grey), out).ok());
  EXPECT_TRUE(out.empty()) << out.size() << " detections on a grey image";
}

TEST(ConeNet, TruncatedModelIsAParseErrorNamingTheFile) {
  const std::vector<char> bytes = read_bytes(kModel);
  ASSERT_GT(bytes.size(), 1000u);
  const auto path = std::filesystem::temp_directory_path() / "fsd_vision_truncated_cone_centernet.onnx";
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  const auto r = CenterNetDetector::load(path.string(), cone_net_options());
  std::filesystem::remove(path);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code(), StatusCode::parse_error) << r.error().to_string();
  EXPECT_NE(r.error().to_string().find("fsd_vision_truncated_cone_centernet.onnx"), std::string::npos)
      << r.error().to_string();
}

}  // namespace
}  // namespace fsd::vision
