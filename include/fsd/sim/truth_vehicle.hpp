// SPDX-License-Identifier: MIT
#pragma once
// The simulated car: blended kinematic/dynamic bicycle (the dynamic model with
// Pacejka tyres above 6 m/s; the kinematic one near standstill, where slip angles
// are undefined) integrated with RK4, behind the actuator models.
#include <cmath>
#include <string>

#include "fsd/core/status.hpp"
#include "fsd/models/blended_model.hpp"
#include "fsd/models/integrators.hpp"
#include "fsd/sim/actuators.hpp"
#include "fsd/sim/truth.hpp"

namespace fsd::sim {

class TruthVehicle {
 public:
  /// At rest at `start`; invalid parameters (the error names the field) or a non-finite
  /// start pose are an error.
  static Expected<TruthVehicle> create(const VehicleParams& params, const Pose2d& start) {
    std::string why;
    if (!params.valid(&why)) return Status(StatusCode::invalid_argument, "VehicleParams: " + why);
    if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.yaw))
      return Status(StatusCode::invalid_argument, "TruthVehicle: the start pose is not finite");
    return TruthVehicle(params, start);
  }

  void reset(const Pose2d& start) noexcept {
    x_.setZero();
    x_[kX] = start.x;
    x_[kY] = start.y;
    x_[kYaw] = start.yaw;
    steering_.reset();
    force_N_ = 0.0;
    requested_N_ = 0.0;
    t_s_ = 0.0;
    xdot_.setZero();
  }

  /// Advances the world by dt under `cmd`.
  void step(const VehicleCommand& cmd, double dt_s) noexcept {
    const double steer = steering_.step(cmd.steer_rad, dt_s);
    // Motors and brakes answer with a first-order lag, then their limits apply.
    const double tau = params_.force_time_constant_s;
    requested_N_ += (std::isfinite(cmd.force_N) ? cmd.force_N - requested_N_ : 0.0) *
                    (tau > 0.0 ? std::min(1.0, dt_s / tau) : 1.0);
    force_N_ = drivetrain_.force(requested_N_, x_[kVx]);
    const VehicleInput<double> u(steer, force_N_);
    x_ = rk4_step(model_, x_, u, dt_s);
    x_[kYaw] = wrap_angle(x_[kYaw]);
    // The model has no reverse gear: a braking car stops instead of reversing.
    if (x_[kVx] < 0.0) {
      x_[kVx] = 0.0;
      x_[kVy] = 0.0;
      x_[kYawRate] = 0.0;
    }
    xdot_ = model_(x_, u);
    t_s_ += dt_s;
  }

  TruthSample truth() const noexcept {
    TruthSample s;
    s.t_s = t_s_;
    s.pose = {x_[kX], x_[kY], x_[kYaw]};
    s.velocity_mps = {x_[kVx], x_[kVy]};
    s.yaw_rate_radps = x_[kYawRate];
    // Inertial acceleration in the vehicle frame: dv/dt + r x v.
    s.accel_mps2 = {xdot_[kVx] - x_[kYawRate] * x_[kVy], xdot_[kVy] + x_[kYawRate] * x_[kVx]};
    s.steer_rad = steering_.angle_rad();
    return s;
  }

  const VehicleState<double>& state() const noexcept { return x_; }
  double applied_force_N() const noexcept { return force_N_; }
  double time_s() const noexcept { return t_s_; }
  const VehicleParams& params() const noexcept { return params_; }

 private:
  TruthVehicle(const VehicleParams& params, const Pose2d& start) noexcept
      : params_(params), model_{params, {}, 0.05}, steering_(params), drivetrain_(params) {
    reset(start);
  }

  VehicleParams params_;
  BlendedModel<double> model_;
  SteeringActuator steering_;
  Drivetrain drivetrain_;
  VehicleState<double> x_ = VehicleState<double>::Zero();
  VehicleState<double> xdot_ = VehicleState<double>::Zero();
  double force_N_ = 0.0;
  double requested_N_ = 0.0;  ///< lagged force request
  double t_s_ = 0.0;
};

}  // namespace fsd::sim
