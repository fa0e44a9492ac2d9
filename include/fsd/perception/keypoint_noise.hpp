// SPDX-License-Identifier: MIT
#pragma once
// Per-keypoint pixel covariance of a keypoint detector, and its estimate from
// annotated vs detected keypoints (paper: "the variance matrix is estimated from the
// errors between annotated key points and the neural network's output").
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>

#include "fsd/core/status.hpp"
#include "fsd/perception/cone_model.hpp"
#include "fsd/perception/detection.hpp"

namespace fsd::perception {

/// Pixel covariance of each keypoint index (same order as ConeKeypointModel).
struct KeypointNoise {
  std::array<Eigen::Matrix2d, kMaxConeKeypoints> covariance_px2;
  std::array<Eigen::Vector2d, kMaxConeKeypoints> bias_px;  ///< mean detected - annotated
  std::array<std::size_t, kMaxConeKeypoints> samples{};

  explicit KeypointNoise(double sigma_px = 2.0) {
    covariance_px2.fill(Eigen::Matrix2d::Identity() * sigma_px * sigma_px);
    bias_px.fill(Eigen::Vector2d::Zero());
  }
};

/// Estimates KeypointNoise from pairs annotated[i] <-> detected[i]. Keypoints valid and
/// finite in both count; an index with fewer than min_samples gets the pooled
/// (all-index) isotropic variance. Errors are taken about their mean (bias reported).
inline Expected<KeypointNoise> estimate_keypoint_noise(std::span<const Detection> annotated,
                                                       std::span<const Detection> detected,
                                                       std::size_t min_samples = 5) {
  if (annotated.size() != detected.size())
    return Status(StatusCode::invalid_argument, "annotated and detected lists differ in length");
  if (min_samples < 2) return Status(StatusCode::invalid_argument, "min_samples must be >= 2");
  std::array<Eigen::Vector2d, kMaxConeKeypoints> sum;
  std::array<Eigen::Matrix2d, kMaxConeKeypoints> outer;
  sum.fill(Eigen::Vector2d::Zero());
  outer.fill(Eigen::Matrix2d::Zero());
  KeypointNoise noise;
  for (std::size_t j = 0; j < annotated.size(); ++j)
    for (std::size_t i = 0; i < kMaxConeKeypoints; ++i) {
      if (!annotated[j].keypoint_valid[i] || !detected[j].keypoint_valid[i]) continue;
      const Eigen::Vector2d e = detected[j].keypoints[i] - annotated[j].keypoints[i];
      if (!e.allFinite()) continue;
      sum[i] += e;
      outer[i] += e * e.transpose();
      ++noise.samples[i];
    }
  double pooled = 0.0;
  std::size_t pooled_n = 0;
  for (std::size_t i = 0; i < kMaxConeKeypoints; ++i) {
    const std::size_t n = noise.samples[i];
    if (n < 2) continue;
    const Eigen::Vector2d mean = sum[i] / static_cast<double>(n);
    noise.bias_px[i] = mean;
    noise.covariance_px2[i] = (outer[i] - static_cast<double>(n) * mean * mean.transpose()) /
                              static_cast<double>(n - 1);
    pooled += noise.covariance_px2[i].trace() * static_cast<double>(n - 1);
    pooled_n += 2 * (n - 1);
  }
  if (pooled_n == 0) return Status(StatusCode::invalid_argument, "no keypoint pairs to estimate from");
  const double pooled_var = std::max(pooled / static_cast<double>(pooled_n), 1e-4);
  for (std::size_t i = 0; i < kMaxConeKeypoints; ++i)
    if (noise.samples[i] < min_samples) noise.covariance_px2[i] = Eigen::Matrix2d::Identity() * pooled_var;
  return noise;
}

}  // namespace fsd::perception
