// SPDX-License-Identifier: MIT
#pragma once
// Kinematic bicycle in the shared 6-state layout. Valid at low speed where the
// tyres do not slip: the rear axle moves along its own heading, so the lateral
// velocity and yaw rate are fixed by the steering angle:
//   vy = vx * lr * tan(d) / L,   r = vx * tan(d) / L.
// vy and r are kept as states (so the model can be blended with the dynamic
// one) and relax to those values with time constant `relaxation_s`.
#include <cmath>

#include "fsd/models/resistance.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/models/vehicle_state.hpp"

namespace fsd {

template <typename T>
struct KinematicBicycle {
  using State = VehicleState<T>;
  using Input = VehicleInput<T>;

  VehicleParams params{};
  double relaxation_s = 0.05;

  State operator()(const State& x, const Input& u) const {
    using std::tan;
    State xdot;
    planar_kinematics(x, xdot);
    const T L(params.wheelbase_m());
    const T k = tan(u[kSteer]) / L;  // path curvature of the rear axle
    const T ax = (u[kForce] - resistance_force(params, x[kVx])) / T(params.mass_kg);
    const T vy_kin = x[kVx] * T(params.lr_m) * k;
    const T r_kin = x[kVx] * k;
    const T inv_tau(1.0 / relaxation_s);
    xdot[kVx] = ax;
    // Derivative of the kinematic constraint (steering held over the step) plus
    // a pull back onto it when the state came from the dynamic model.
    xdot[kVy] = ax * T(params.lr_m) * k + (vy_kin - x[kVy]) * inv_tau;
    xdot[kYawRate] = ax * k + (r_kin - x[kYawRate]) * inv_tau;
    return xdot;
  }
};

using KinematicBicycled = KinematicBicycle<double>;
using KinematicBicyclef = KinematicBicycle<float>;

}  // namespace fsd
