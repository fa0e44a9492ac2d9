// SPDX-License-Identifier: MIT
#pragma once
// State and input layout shared by the kinematic, dynamic and blended models.
#include <Eigen/Core>

namespace fsd {

/// x = [X, Y, yaw, vx, vy, r]: earth-frame position of the CG, heading, body-frame
/// velocity of the CG and yaw rate.
enum VehicleStateIndex : int { kX = 0, kY, kYaw, kVx, kVy, kYawRate };
inline constexpr int kVehicleStateSize = 6;
/// u = [steer, force]: front wheel steering angle [rad] and net longitudinal
/// tyre force [N] (positive drives, negative brakes).
enum VehicleInputIndex : int { kSteer = 0, kForce };
inline constexpr int kVehicleInputSize = 2;

template <typename T>
using VehicleState = Eigen::Matrix<T, kVehicleStateSize, 1>;
template <typename T>
using VehicleInput = Eigen::Matrix<T, kVehicleInputSize, 1>;

}  // namespace fsd
