// SPDX-License-Identifier: MIT
#pragma once
// Non-owning fsd::perception views of OpenCV matrices (no copies).
#include <opencv2/core.hpp>

#include "fsd/perception/depth_cluster.hpp"
#include "fsd/perception/detection.hpp"

namespace fsd::vision {

/// View of a CV_8UC3 BGR image; an empty view for any other type.
inline perception::ImageView image_view(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  return {bgr.ptr<std::uint8_t>(0), bgr.cols, bgr.rows, bgr.step[0]};
}
/// View of a CV_32FC1 depth image; an empty view for any other type.
inline perception::DepthImageView depth_view(const cv::Mat& depth) {
  if (depth.empty() || depth.type() != CV_32FC1) return {};
  return {depth.ptr<float>(0), depth.cols, depth.rows, depth.step[0] / sizeof(float)};
}
/// Wraps a view as a cv::Mat header (no copy; the view's memory must outlive it).
inline cv::Mat as_mat(const perception::ImageView& v) {
  return cv::Mat(v.height, v.width, CV_8UC3, const_cast<std::uint8_t*>(v.data), v.stride);
}

}  // namespace fsd::vision
