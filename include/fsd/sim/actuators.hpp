// SPDX-License-Identifier: MIT
#pragma once
// Actuator dynamics between the driver's command and the tyres: a steering
// column with rate limit, first-order lag and end stops, and a drivetrain with
// drive-force, power, recuperation, brake and tyre-friction limits.
#include <algorithm>
#include <cmath>

#include "fsd/core/assert.hpp"
#include "fsd/models/vehicle_params.hpp"

namespace fsd::sim {

/// What a driver (oracle, MPC, the full stack) asks for.
struct VehicleCommand {
  double steer_rad = 0.0;  ///< front wheel angle request
  double force_N = 0.0;    ///< longitudinal force request: > 0 drive, < 0 brake
};

class SteeringActuator {
 public:
  /// `p` must be valid (FSD_ASSERT); TruthVehicle::create() checks it, naming the field.
  explicit SteeringActuator(const VehicleParams& p) noexcept
      : max_(p.max_steer_rad), rate_(p.max_steer_rate_radps()), tau_(p.steer_time_constant_s) {
    FSD_ASSERT(p.valid(), "invalid VehicleParams (VehicleParams::valid(&why) says why)");
  }

  /// Advances the wheel angle by dt towards the request.
  double step(double request_rad, double dt_s) noexcept {
    const double target = std::clamp(std::isfinite(request_rad) ? request_rad : angle_, -max_, max_);
    // First-order lag, then the motor's rate limit.
    double rate = tau_ > 0.0 ? (target - angle_) / std::max(tau_, dt_s) : (target - angle_) / dt_s;
    rate = std::clamp(rate, -rate_, rate_);
    angle_ = std::clamp(angle_ + rate * dt_s, -max_, max_);
    return angle_;
  }
  double angle_rad() const noexcept { return angle_; }
  void reset(double angle_rad = 0.0) noexcept { angle_ = angle_rad; }

 private:
  double max_, rate_, tau_;
  double angle_ = 0.0;
};

class Drivetrain {
 public:
  /// `p` must be valid (FSD_ASSERT); TruthVehicle::create() checks it, naming the field.
  explicit Drivetrain(const VehicleParams& p) noexcept : p_(p) {
    FSD_ASSERT(p.valid(), "invalid VehicleParams (VehicleParams::valid(&why) says why)");
  }

  /// Force the tyres actually deliver for a request at speed vx. Drive force is
  /// limited by the motors and their power; braking uses recuperation first,
  /// then the hydraulic brakes; both are capped by tyre friction. Brakes never
  /// push a car that is standing still backwards.
  double force(double request_N, double vx_mps) const noexcept {
    if (!std::isfinite(request_N)) return 0.0;
    const double friction =
        p_.friction_scale * std::min(p_.tire_front.D, p_.tire_rear.D) * p_.mass_kg * p_.gravity_mps2;
    if (request_N >= 0.0) {
      const double power_limit = p_.max_power_W / std::max(std::abs(vx_mps), 1.0);
      return std::min({request_N, p_.max_drive_force_N, power_limit, friction});
    }
    if (vx_mps <= 0.0) return 0.0;
    // Fade braking out over the last 0.2 m/s so the car settles at rest.
    const double fade = std::min(1.0, vx_mps / 0.2);
    const double brake = std::min({-request_N, p_.max_recuperation_force_N + p_.max_brake_force_N, friction});
    return -brake * fade;
  }
  /// Part of a braking force the motors can recuperate.
  double recuperated(double force_N) const noexcept {
    return force_N < 0.0 ? std::max(force_N, -p_.max_recuperation_force_N) : 0.0;
  }

 private:
  VehicleParams p_;
};

}  // namespace fsd::sim
