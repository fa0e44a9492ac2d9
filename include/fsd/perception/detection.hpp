// SPDX-License-Identifier: MIT
#pragma once
// What a cone detector reports per image: boxes, colour scores and keypoints, and
// the detector interface the camera pipeline calls (implemented in fsd::vision by a
// CenterNet ONNX model and by a classical colour-segmentation detector).
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/status.hpp"
#include "fsd/perception/cone_model.hpp"

namespace fsd::perception {

/// Axis-aligned box in pixels, [x0, x1) x [y0, y1).
struct BoundingBox {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  double width() const noexcept { return x1 - x0; }
  double height() const noexcept { return y1 - y0; }
  Eigen::Vector2d center() const noexcept { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
  bool finite() const noexcept {
    return std::isfinite(x0) && std::isfinite(y0) && std::isfinite(x1) && std::isfinite(y1);
  }
  bool empty() const noexcept { return !(x1 > x0) || !(y1 > y0); }
};

/// One detected cone. Keypoints are in the order of ConeKeypointModel; a keypoint the
/// detector did not find has keypoint_valid[i] == false.
struct Detection {
  BoundingBox box;
  float score = 0.0f;                                   ///< detection confidence [0, 1]
  std::array<float, kConeColorCount> colour_scores{};   ///< per ConeColor
  std::array<Eigen::Vector2d, kMaxConeKeypoints> keypoints{};
  std::array<bool, kMaxConeKeypoints> keypoint_valid{};
  int camera = 0;                                       ///< index of the camera that saw it

  ConeColor colour() const noexcept {
    std::size_t best = 0;
    for (std::size_t i = 1; i < kConeColorCount; ++i)
      if (colour_scores[i] > colour_scores[best]) best = i;
    return colour_scores[best] > 0.0f ? static_cast<ConeColor>(best) : ConeColor::unknown;
  }
  std::size_t valid_keypoints() const noexcept {
    std::size_t n = 0;
    for (bool v : keypoint_valid) n += v ? 1u : 0u;
    return n;
  }
};

/// Non-owning view of an 8-bit BGR image (OpenCV's layout), row stride in bytes.
struct ImageView {
  const std::uint8_t* data = nullptr;
  int width = 0, height = 0;
  std::size_t stride = 0;
  bool empty() const noexcept { return data == nullptr || width <= 0 || height <= 0; }
};

/// Runtime-pluggable detector (the one virtual interface of the module: detectors are
/// chosen by configuration, and each call is per image, not per pixel).
class ConeDetector {
 public:
  virtual ~ConeDetector() = default;
  /// Appends the detections of `image` to `out` (cleared first). Empty or malformed
  /// images give a non-ok Status and no detections.
  virtual Status detect(const ImageView& image, std::vector<Detection>& out) = 0;
};

}  // namespace fsd::perception
