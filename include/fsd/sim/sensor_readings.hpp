// SPDX-License-Identifier: MIT
#pragma once
// Outputs of the sensor simulators: what the car's drivers would deliver, with
// the time the measurement refers to (t_s) and the time it becomes available to
// the software (arrival_s = t_s + latency). Plain data; the stack converts them
// into its own measurement types.
#include <Eigen/Core>
#include <vector>

#include "fsd/core/cone.hpp"

namespace fsd::sim {

enum class GnssFix : unsigned char { rtk = 0, degraded };

struct GnssReading {
  double t_s = 0.0;
  double arrival_s = 0.0;
  GnssFix fix = GnssFix::rtk;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();      ///< antenna reference point = CG, ENU
  double yaw_rad = 0.0;                                      ///< dual-antenna heading
  Eigen::Vector2d velocity_enu_mps = Eigen::Vector2d::Zero();  ///< earth-frame velocity
  double position_sigma_m = 0.0;   ///< noise sigma used for this reading
  double yaw_sigma_rad = 0.0;
  double velocity_sigma_mps = 0.0;
};

struct ImuReading {
  double t_s = 0.0;
  double arrival_s = 0.0;
  Eigen::Vector2d accel_mps2 = Eigen::Vector2d::Zero();  ///< vehicle frame, gravity removed
  double yaw_rate_radps = 0.0;
};

struct GssReading {
  double t_s = 0.0;
  double arrival_s = 0.0;
  /// Velocity of the sensor's mounting point in the vehicle frame:
  /// v_cg + r x p_gss.
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
};

struct DetectedCone {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  ///< vehicle frame
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Identity();
  ConeColor color = ConeColor::unknown;  ///< reported class (may be wrong or unknown)
  bool false_positive = false;           ///< ground truth for tests: not a real cone
  int true_index = -1;                   ///< index into the world's cone list, -1 if false positive
};

struct ConeDetection {
  double t_s = 0.0;
  double arrival_s = 0.0;
  std::vector<DetectedCone> cones;
};

}  // namespace fsd::sim
