// SPDX-License-Identifier: MIT
#pragma once
// The vehicle EKF's output at one time: state, covariance and the fallback mode that
// produced it.
#include <Eigen/Core>

#include "fsd/core/pose2.hpp"
#include "fsd/estimation/rigid_body_step.hpp"
#include "fsd/estimation/sensor_health.hpp"
#include "fsd/estimation/vehicle_models.hpp"

namespace fsd::estimation {

/// The filter's output at one time.
struct VehicleEstimate {
  bool initialized = false;
  double t_s = 0.0;
  VehicleEkfState<double> x = VehicleEkfState<double>::Zero();
  VehicleEkfCovariance<double> P = VehicleEkfCovariance<double>::Identity();
  FallbackMode mode = FallbackMode::all_sensors;
  bool kinematic_model = false;  ///< the kinematic fallback model is predicting

  double X_m() const noexcept { return x[kRbX]; }
  double Y_m() const noexcept { return x[kRbY]; }
  double yaw_rad() const noexcept { return x[kRbYaw]; }
  double vx_mps() const noexcept { return x[kRbVx]; }
  double vy_mps() const noexcept { return x[kRbVy]; }
  double yaw_rate_radps() const noexcept { return x[kRbYawRate]; }
  double ax_mps2() const noexcept { return x[kRbAx]; }
  double ay_mps2() const noexcept { return x[kRbAy]; }
  Pose2<double> pose() const noexcept { return {x[kRbX], x[kRbY], x[kRbYaw]}; }
};

}  // namespace fsd::estimation
