// SPDX-License-Identifier: MIT
#pragma once
// Physical parameters of the car. Defaults describe a typical electric Formula
// Student car (around 230 kg with its autonomous kit, 1.53 m wheelbase); replace
// them with your own measured values.
#include <cmath>
#include <string>

namespace fsd {

/// Simplified Pacejka "magic formula" coefficients for one axle:
/// Fy = mu * D * Fz * sin(C * atan(B*a - E*(B*a - atan(B*a)))), a = slip angle [rad].
struct TireCoefficients {
  double B = 10.0;  ///< stiffness factor
  double C = 1.4;   ///< shape factor
  double D = 1.5;   ///< peak factor (peak lateral force / normal load at mu = 1)
  double E = 0.3;   ///< curvature factor (<= 1)
};

struct VehicleParams {
  // Mass and geometry.
  double mass_kg = 230.0;
  double yaw_inertia_kgm2 = 110.0;
  double lf_m = 0.80;           ///< CG to front axle
  double lr_m = 0.73;           ///< CG to rear axle
  double track_width_m = 1.22;
  double front_overhang_m = 0.55;  ///< front axle to front wing (footprint for cone hits)
  double rear_overhang_m = 0.45;   ///< rear axle to the rear of the car
  double overall_width_m = 1.45;
  double gravity_mps2 = 9.81;

  // Tyres and road.
  TireCoefficients tire_front{10.0, 1.4, 1.5, 0.3};
  TireCoefficients tire_rear{11.0, 1.4, 1.55, 0.3};
  double friction_scale = 1.0;  ///< road friction relative to the tyre data (wet ~ 0.6)

  // Aerodynamics and resistance.
  double air_density_kgpm3 = 1.2;
  double drag_area_m2 = 1.2;        ///< Cd * A
  double downforce_area_m2 = 2.5;   ///< Cl * A, split by aero_balance_front
  double aero_balance_front = 0.45;
  double rolling_resistance = 0.015;  ///< coefficient times normal load

  // Steering actuator (paper: full lock to full lock in 0.4 s).
  double max_steer_rad = 0.60;  ///< ~34 deg: a 9 m (outside) hairpin needs ~0.49 rad
  double lock_to_lock_time_s = 0.4;
  double steer_time_constant_s = 0.04;  ///< first-order lag of the steering column

  // Drivetrain (forces at the contact patch, all four motors together).
  double max_drive_force_N = 2600.0;
  double max_recuperation_force_N = 1800.0;  ///< braking the motors can do
  double max_brake_force_N = 4500.0;         ///< hydraulic brakes (and EBS)
  double max_power_W = 80000.0;
  double force_time_constant_s = 0.03;  ///< motor/brake force response (first-order lag)

  double wheelbase_m() const { return lf_m + lr_m; }
  /// Max steering rate implied by the lock-to-lock time.
  double max_steer_rate_radps() const { return 2.0 * max_steer_rad / lock_to_lock_time_s; }

  /// True when every parameter is physically meaningful; otherwise explains why.
  bool valid(std::string* why = nullptr) const {
    auto fail = [&](const char* msg) {
      if (why) *why = msg;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
    if (!pos(mass_kg)) return fail("mass_kg must be finite and > 0");
    if (!pos(yaw_inertia_kgm2)) return fail("yaw_inertia_kgm2 must be finite and > 0");
    if (!pos(lf_m) || !pos(lr_m)) return fail("lf_m and lr_m must be finite and > 0");
    if (!pos(track_width_m)) return fail("track_width_m must be finite and > 0");
    if (!nonneg(front_overhang_m) || !nonneg(rear_overhang_m) || !pos(overall_width_m))
      return fail("footprint (overhangs >= 0, overall_width_m > 0) must be finite");
    if (!pos(gravity_mps2)) return fail("gravity_mps2 must be finite and > 0");
    for (const TireCoefficients* t : {&tire_front, &tire_rear}) {
      if (!pos(t->B) || !pos(t->C) || !pos(t->D)) return fail("tyre B, C, D must be finite and > 0");
      if (!std::isfinite(t->E) || t->E > 1.0) return fail("tyre E must be finite and <= 1");
    }
    if (!pos(friction_scale)) return fail("friction_scale must be finite and > 0");
    if (!nonneg(air_density_kgpm3) || !nonneg(drag_area_m2) || !nonneg(downforce_area_m2))
      return fail("aerodynamic coefficients must be finite and >= 0");
    if (!(aero_balance_front >= 0.0 && aero_balance_front <= 1.0))
      return fail("aero_balance_front must be in [0, 1]");
    if (!nonneg(rolling_resistance)) return fail("rolling_resistance must be finite and >= 0");
    if (!pos(max_steer_rad) || max_steer_rad >= 1.5)
      return fail("max_steer_rad must be in (0, 1.5) rad");
    if (!pos(lock_to_lock_time_s)) return fail("lock_to_lock_time_s must be finite and > 0");
    if (!nonneg(steer_time_constant_s)) return fail("steer_time_constant_s must be finite and >= 0");
    if (!nonneg(max_drive_force_N) || !nonneg(max_recuperation_force_N) || !nonneg(max_brake_force_N))
      return fail("force limits must be finite and >= 0");
    if (!pos(max_power_W)) return fail("max_power_W must be finite and > 0");
    if (!nonneg(force_time_constant_s)) return fail("force_time_constant_s must be finite and >= 0");
    return true;
  }
};

}  // namespace fsd
