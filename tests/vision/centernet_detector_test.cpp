// SPDX-License-Identifier: MIT
#include "fsd/vision/centernet_detector.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fsd::vision {
namespace {

TEST(CenterNetDetector, MissingModelIsNotFound) {
  const auto r = CenterNetDetector::load("/nonexistent/cones.onnx");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code(), StatusCode::not_found);
  EXPECT_EQ(CenterNetDetector::load("").error().code(), StatusCode::not_found);
}

TEST(CenterNetDetector, InvalidModelIsAParseError) {
  const auto path = std::filesystem::temp_directory_path() / "fsd_vision_invalid_model.onnx";
  {
    std::ofstream f(path, std::ios::binary);
    f << "this is not a protobuf";
  }
  const auto r = CenterNetDetector::load(path.string());
  std::filesystem::remove(path);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code(), StatusCode::parse_error) << r.error().to_string();
}

TEST(CenterNetDetector, ImpossibleOptionsAreRejected) {
  CenterNetDetectorOptions o;
  o.input_width = 0;
  EXPECT_EQ(CenterNetDetector::load("/nonexistent.onnx", o).error().code(), StatusCode::invalid_argument);
  o = {};
  o.output_names.pop_back();
  EXPECT_EQ(CenterNetDetector::load("/nonexistent.onnx", o).error().code(), StatusCode::invalid_argument);
}

}  // namespace
}  // namespace fsd::vision
