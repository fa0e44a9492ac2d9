// SPDX-License-Identifier: MIT
#pragma once
// What the world knows about the car at one instant: the input to every sensor
// simulator. Earth frame ENU (x east, y north), vehicle frame x forward, y left.
#include <Eigen/Core>

#include "fsd/core/pose2.hpp"

namespace fsd::sim {

struct TruthSample {
  double t_s = 0.0;
  Pose2d pose{};                                        ///< CG pose in the earth frame
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  ///< CG velocity, vehicle frame (vx, vy)
  double yaw_rate_radps = 0.0;
  /// Inertial acceleration of the CG in the vehicle frame, gravity removed
  /// (what an ideal IMU at the CG measures).
  Eigen::Vector2d accel_mps2 = Eigen::Vector2d::Zero();
  double steer_rad = 0.0;  ///< actual front wheel angle (after the actuator)
};

}  // namespace fsd::sim
