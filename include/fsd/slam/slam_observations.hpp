// SPDX-License-Identifier: MIT
#pragma once
// The observations of one FastSLAM update as the particles use them: checked, their
// covariance floored, and transformed into the world frame of each particle's pose. Also
// the 1-D Gaussian log density of the pose and prior weights.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/slam/fast_slam_options.hpp"
#include "fsd/slam/fast_slam_types.hpp"
#include "fsd/slam/landmark.hpp"

namespace fsd::slam {

/// Observations used per update; the later ones are invalid.
inline constexpr std::size_t kMaxSlamObservations = 128;

/// An observation as the filter uses it.
struct SlamObservation {
  Eigen::Vector2d z;  // vehicle frame
  Eigen::Matrix2d R;  // vehicle frame, floored
  ConeColor color;
  double range;
  std::size_t input;  // index in the caller's span
};

/// log N(d; 0, sigma^2).
inline double log_gauss1(double d, double sigma) noexcept {
  return -0.5 * d * d / (sigma * sigma) - std::log(sigma) - 0.5 * std::log(2.0 * std::numbers::pi);
}

/// The usable observations of `in` into `obs` (R symmetrised and floored at
/// min_variance_m2); the others (non-finite, not positive semi-definite, too uncertain,
/// beyond observation_max_range_m or beyond the first kMaxSlamObservations) are counted
/// in r.invalid_observations.
inline void prepare_observations(std::span<const ConeObservation> in, const FastSlamOptions& o,
                                 std::vector<SlamObservation>& obs, SlamUpdateResult& r) noexcept {
  obs.clear();
  const double floor = o.min_variance_m2;
  const double max_var = o.max_observation_sigma_m * o.max_observation_sigma_m;
  for (const auto& c : in) {
    const bool finite = c.position_m.allFinite() && c.covariance_m2.allFinite();
    const double range = finite ? c.position_m.norm() : 0.0;
    const Eigen::Matrix2d R = finite ? Eigen::Matrix2d(0.5 * (c.covariance_m2 + c.covariance_m2.transpose())) : Eigen::Matrix2d::Zero();
    const bool psd = finite && R(0, 0) >= 0.0 && R(1, 1) >= 0.0 && R.determinant() >= -1e-12;
    if (!psd || R.trace() > 2.0 * max_var || range > o.observation_max_range_m ||
        static_cast<std::size_t>(&c - in.data()) >= kMaxSlamObservations) {
      ++r.invalid_observations;
      continue;
    }
    obs.push_back(SlamObservation{c.position_m, R + Eigen::Matrix2d::Identity() * floor, c.color, range,
                                  static_cast<std::size_t>(&c - in.data())});
  }
  r.observations_used = obs.size();
}

/// A particle's pose with its trigonometry done once, for the per-observation loops:
/// Pose2d::transform for points and the rotation of a covariance into the world frame.
struct ParticleFrame {
  double c, s, x, y;
  explicit ParticleFrame(const Pose2d& pose) noexcept
      : c(std::cos(pose.yaw)), s(std::sin(pose.yaw)), x(pose.x), y(pose.y) {}
  Eigen::Vector2d to_world(const Eigen::Vector2d& z) const noexcept {
    return {c * z.x() - s * z.y() + x, s * z.x() + c * z.y() + y};
  }
  Eigen::Matrix2d to_world(const Eigen::Matrix2d& R) const noexcept {
    Eigen::Matrix2d rot;
    rot << c, -s, s, c;
    return rot * R * rot.transpose();
  }
};

}  // namespace fsd::slam
