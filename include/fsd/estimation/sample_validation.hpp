// SPDX-License-Identifier: MIT
#pragma once
// Plausibility checks of one sensor sample before the vehicle EKF uses it: finite
// values and times, symmetric positive-definite covariances, a steering angle inside the
// mechanical range. A sample failing any check is rejected as invalid, never fused.
#include <Eigen/Core>
#include <cmath>
#include <variant>

#include "fsd/estimation/sensor_samples.hpp"

namespace fsd::estimation {

/// Dimension of a sensor's measurement (heading, yaw rate and steering are scalars).
constexpr int measurement_dof(SensorId id) noexcept {
  switch (id) {
    case SensorId::gnss_heading:
    case SensorId::imu_yaw_rate:
    case SensorId::steering: return 1;
    default: return 2;
  }
}
/// "" for a finite, symmetric positive-definite 2 x 2 covariance, otherwise what is wrong
/// with it (it is the measurement noise of the update, whose innovation covariance must
/// stay invertible).
inline const char* check_covariance(const Eigen::Matrix2d& c) noexcept {
  if (!c.allFinite()) return "covariance is not finite";
  if (!(c(0, 0) > 0.0 && c(1, 1) > 0.0 && c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0) > 0.0) || std::abs(c(0, 1) - c(1, 0)) > 1e-12 * c.trace())
    return "covariance is not symmetric positive definite";
  return "";
}
/// "" when the sample is usable, otherwise what is wrong with it.
inline const char* validate_sample(const SensorSample& s) noexcept {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(sample_time(s))) return "timestamp is not finite";
  switch (sample_sensor(s)) {
    case SensorId::gnss_position: {
      const auto& v = std::get<GnssPositionSample>(s);
      return v.position_m.allFinite() ? check_covariance(v.cov_m2) : "GNSS position is not finite";
    }
    case SensorId::gnss_heading: {
      const auto& v = std::get<GnssHeadingSample>(s);
      if (!finite(v.yaw_rad)) return "GNSS heading is not finite";
      return (finite(v.var_rad2) && v.var_rad2 > 0.0) ? "" : "heading variance must be finite and > 0";
    }
    case SensorId::gnss_velocity: {
      const auto& v = std::get<GnssVelocitySample>(s);
      return v.velocity_mps.allFinite() ? check_covariance(v.cov_m2ps2) : "GNSS velocity is not finite";
    }
    case SensorId::imu_accel: {
      const auto& v = std::get<ImuAccelSample>(s);
      return v.accel_mps2.allFinite() ? check_covariance(v.cov_m2ps4) : "IMU acceleration is not finite";
    }
    case SensorId::imu_yaw_rate: {
      const auto& v = std::get<ImuYawRateSample>(s);
      if (!finite(v.yaw_rate_radps)) return "IMU yaw rate is not finite";
      return (finite(v.var_rad2ps2) && v.var_rad2ps2 > 0.0) ? "" : "yaw-rate variance must be finite and > 0";
    }
    case SensorId::gss: {
      const auto& v = std::get<GssSample>(s);
      return v.velocity_mps.allFinite() ? check_covariance(v.cov_m2ps2) : "GSS velocity is not finite";
    }
    case SensorId::steering: {
      const auto& v = std::get<SteeringSample>(s);
      return (finite(v.steer_rad) && std::abs(v.steer_rad) < 1.5) ? "" : "steering angle must be finite, |d| < 1.5 rad";
    }
  }
  return "unknown sensor id";
}

}  // namespace fsd::estimation
