// SPDX-License-Identifier: MIT
#pragma once
// The FastSLAM filter's modes and its outputs per update: what an update did, and the
// weighted mean pose over the particles.
#include <Eigen/Core>
#include <cstddef>

#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"

namespace fsd::slam {

enum class SlamMode : unsigned char { mapping, localisation, acceleration_prior, skidpad_prior };

constexpr const char* to_string(SlamMode m) noexcept {
  switch (m) {
    case SlamMode::mapping: return "mapping";
    case SlamMode::localisation: return "localisation";
    case SlamMode::acceleration_prior: return "acceleration_prior";
    case SlamMode::skidpad_prior: return "skidpad_prior";
  }
  return "invalid";
}

/// Outcome of one update (allocation-free: no message strings).
struct SlamUpdateResult {
  StatusCode status = StatusCode::ok;
  std::size_t observations_used = 0;
  std::size_t invalid_observations = 0;  ///< non-finite, too uncertain, too far, or beyond the buffer
  std::size_t matched = 0;               ///< of the best particle
  std::size_t new_cones = 0;             ///< of the best particle
  double match_fraction = 1.0;           ///< matched / used, best particle
  double n_eff = 0.0;                    ///< before resampling
  bool resampled = false;
  bool weights_reset = false;  ///< degenerate weights (all zero / NaN): reset to uniform
  bool kidnap_alarm = false;
  bool relocalised = false;
};

/// Weighted mean pose over the particles (circular mean of the yaw).
struct PoseEstimate {
  Pose2d pose{};
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< (x, y, yaw)
};

}  // namespace fsd::slam
