// SPDX-License-Identifier: MIT
#pragma once
// Forces both bicycle models share: driving resistance and the earth-frame
// kinematics of a planar rigid body.
#include <cmath>

#include "fsd/models/vehicle_params.hpp"
#include "fsd/models/vehicle_state.hpp"

namespace fsd {

/// Aerodynamic drag plus rolling resistance opposing body-frame speed vx [N].
/// Rolling resistance is faded in with tanh so it is smooth (differentiable) at
/// standstill and never pushes a car that is not moving.
template <typename T>
T resistance_force(const VehicleParams& p, const T& vx) {
  using std::abs;
  using std::tanh;
  const T drag = T(0.5 * p.air_density_kgpm3 * p.drag_area_m2) * vx * abs(vx);
  const T rolling = T(p.rolling_resistance * p.mass_kg * p.gravity_mps2) * tanh(vx / T(0.3));
  return drag + rolling;
}

/// Writes dX, dY, dyaw of a rigid body from the body-frame velocity in x.
template <typename T>
void planar_kinematics(const VehicleState<T>& x, VehicleState<T>& xdot) {
  using std::cos;
  using std::sin;
  const T c = cos(x[kYaw]), s = sin(x[kYaw]);
  xdot[kX] = c * x[kVx] - s * x[kVy];
  xdot[kY] = s * x[kVx] + c * x[kVy];
  xdot[kYaw] = x[kYawRate];
}

}  // namespace fsd
