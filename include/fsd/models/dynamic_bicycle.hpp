// SPDX-License-Identifier: MIT
#pragma once
// Dynamic single-track model with Pacejka lateral tyre forces, aerodynamic
// downforce on the normal loads, drag and rolling resistance. The longitudinal
// force acts at the rear axle (no longitudinal slip model); the front lateral
// force acts along the steered wheel.
#include <cmath>

#include "fsd/models/resistance.hpp"
#include "fsd/models/tire.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/models/vehicle_state.hpp"

namespace fsd {

template <typename T>
struct TireForces {
  T front_N;
  T rear_N;
  T alpha_front_rad;
  T alpha_rear_rad;
};

template <typename T>
struct DynamicBicycle {
  using State = VehicleState<T>;
  using Input = VehicleInput<T>;

  VehicleParams params{};

  /// Lateral tyre forces for state x and steering angle `steer`. Needs vx > 0
  /// (the slip angles are undefined at standstill; the blended model never
  /// evaluates this model there).
  TireForces<T> tire_forces(const State& x, const T& steer) const {
    using std::atan2;
    const VehicleParams& p = params;
    const T L(p.wheelbase_m());
    const T aero = T(0.5 * p.air_density_kgpm3 * p.downforce_area_m2) * x[kVx] * x[kVx];
    const T mg(p.mass_kg * p.gravity_mps2);
    const T fz_f = mg * T(p.lr_m) / L + aero * T(p.aero_balance_front);
    const T fz_r = mg * T(p.lf_m) / L + aero * T(1.0 - p.aero_balance_front);
    const T a_f = steer - atan2(x[kVy] + T(p.lf_m) * x[kYawRate], x[kVx]);
    const T a_r = -atan2(x[kVy] - T(p.lr_m) * x[kYawRate], x[kVx]);
    return {pacejka_lateral_force(p.tire_front, p.friction_scale, a_f, fz_f),
            pacejka_lateral_force(p.tire_rear, p.friction_scale, a_r, fz_r), a_f, a_r};
  }

  State operator()(const State& x, const Input& u) const {
    using std::cos;
    using std::sin;
    const VehicleParams& p = params;
    State xdot;
    planar_kinematics(x, xdot);
    const TireForces<T> f = tire_forces(x, u[kSteer]);
    const T m(p.mass_kg);
    const T fx = u[kForce] - resistance_force(p, x[kVx]);
    const T cd = cos(u[kSteer]), sd = sin(u[kSteer]);
    xdot[kVx] = (fx - f.front_N * sd) / m + x[kVy] * x[kYawRate];
    xdot[kVy] = (f.rear_N + f.front_N * cd) / m - x[kVx] * x[kYawRate];
    xdot[kYawRate] = (f.front_N * T(p.lf_m) * cd - f.rear_N * T(p.lr_m)) / T(p.yaw_inertia_kgm2);
    return xdot;
  }
};

using DynamicBicycled = DynamicBicycle<double>;
using DynamicBicyclef = DynamicBicycle<float>;

}  // namespace fsd
