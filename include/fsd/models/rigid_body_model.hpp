// SPDX-License-Identifier: MIT
#pragma once
// The estimator's process model (paper, "State estimation"): a planar rigid body
// with constant acceleration and constant yaw rate,
//   dX/dt = cos(psi) vx - sin(psi) vy,   dY/dt = sin(psi) vx + cos(psi) vy,
//   dpsi/dt = r,   dv/dt = a + r (vy, -vx),   da/dt = 0,   dr/dt = 0,
// with v = (vx, vy) and a = (ax, ay) in the vehicle frame (what an IMU measures,
// gravity removed).
#include <Eigen/Core>
#include <cmath>

namespace fsd {

enum RigidBodyIndex : int { kRbX = 0, kRbY, kRbYaw, kRbVx, kRbVy, kRbYawRate, kRbAx, kRbAy };
inline constexpr int kRigidBodyStateSize = 8;

template <typename T>
using RigidBodyState = Eigen::Matrix<T, kRigidBodyStateSize, 1>;

template <typename T>
struct RigidBodyModel {
  using State = RigidBodyState<T>;

  State operator()(const State& x) const {
    using std::cos;
    using std::sin;
    State xdot = State::Zero();
    const T c = cos(x[kRbYaw]), s = sin(x[kRbYaw]);
    xdot[kRbX] = c * x[kRbVx] - s * x[kRbVy];
    xdot[kRbY] = s * x[kRbVx] + c * x[kRbVy];
    xdot[kRbYaw] = x[kRbYawRate];
    xdot[kRbVx] = x[kRbAx] + x[kRbYawRate] * x[kRbVy];
    xdot[kRbVy] = x[kRbAy] - x[kRbYawRate] * x[kRbVx];
    return xdot;
  }
};

using RigidBodyModeld = RigidBodyModel<double>;
using RigidBodyModelf = RigidBodyModel<float>;

}  // namespace fsd
