// SPDX-License-Identifier: MIT
#pragma once
// What the vehicle EKF consumes: one plain struct per sensor, each with a
// timestamp in seconds (any monotonic clock shared by all sensors) and its
// own covariance (defaults are typical values for an RTK dual-antenna GNSS/INS,
// an automotive IMU and an optical ground-speed sensor; set them from your
// sensor's datasheet or the simulator's noise model).
//
// Units SI, frames ISO 8855: earth frame ENU, vehicle frame x forward, y left.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>
#include <variant>

namespace fsd::estimation {

/// Sensor streams, also the index of the per-sensor health and gate options.
enum class SensorId : std::uint8_t {
  gnss_position = 0,
  gnss_heading,
  gnss_velocity,
  imu_accel,
  imu_yaw_rate,
  gss,
  steering,
};
inline constexpr int kSensorCount = 7;

constexpr std::string_view to_string(SensorId s) noexcept {
  switch (s) {
    case SensorId::gnss_position: return "gnss_position";
    case SensorId::gnss_heading: return "gnss_heading";
    case SensorId::gnss_velocity: return "gnss_velocity";
    case SensorId::imu_accel: return "imu_accel";
    case SensorId::imu_yaw_rate: return "imu_yaw_rate";
    case SensorId::gss: return "gss";
    case SensorId::steering: return "steering";
  }
  return "unknown_sensor";
}

constexpr bool is_known(SensorId s) noexcept { return static_cast<unsigned>(s) < static_cast<unsigned>(kSensorCount); }

/// GNSS position of the vehicle origin in the local ENU frame [m].
struct GnssPositionSample {
  double t_s = 0.0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov_m2 = Eigen::Matrix2d::Identity() * (0.02 * 0.02);  ///< RTK fix, 2 cm
};

/// Dual-antenna GNSS heading (yaw, counter-clockwise from ENU east) [rad].
struct GnssHeadingSample {
  double t_s = 0.0;
  double yaw_rad = 0.0;
  double var_rad2 = 0.005 * 0.005;  ///< about 0.3 deg on a 1 m baseline
};

/// GNSS velocity already rotated into the vehicle frame (paper eq. GNSS_vel) [m/s].
struct GnssVelocitySample {
  double t_s = 0.0;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov_m2ps2 = Eigen::Matrix2d::Identity() * (0.03 * 0.03);
};

/// IMU acceleration in the vehicle frame, gravity removed [m/s^2].
struct ImuAccelSample {
  double t_s = 0.0;
  Eigen::Vector2d accel_mps2 = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov_m2ps4 = Eigen::Matrix2d::Identity() * (0.1 * 0.1);
};

/// IMU yaw rate [rad/s].
struct ImuYawRateSample {
  double t_s = 0.0;
  double yaw_rate_radps = 0.0;
  double var_rad2ps2 = 0.005 * 0.005;
};

/// Ground-speed sensor: velocity of its mounting point in the vehicle frame [m/s].
struct GssSample {
  double t_s = 0.0;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov_m2ps2 = Eigen::Matrix2d::Identity() * (0.02 * 0.02);
};

/// Front-wheel steering angle [rad]: input of the kinematic fallback model.
struct SteeringSample {
  double t_s = 0.0;
  double steer_rad = 0.0;
};

/// Any of the samples; the variant index equals the SensorId.
using SensorSample = std::variant<GnssPositionSample, GnssHeadingSample, GnssVelocitySample,
                                  ImuAccelSample, ImuYawRateSample, GssSample, SteeringSample>;

/// A type-erased sample, e.g. decoded from a CAN frame or a log line: values
/// and covariance (row-major) in the units of the typed sample for `sensor`;
/// scalar sensors use value[0] and cov[0]. Converted with to_sample().
struct RawSample {
  SensorId sensor = SensorId::gnss_position;
  double t_s = 0.0;
  std::array<double, 2> value{0.0, 0.0};
  std::array<double, 4> cov{0.0, 0.0, 0.0, 0.0};
};

inline double sample_time(const SensorSample& s) noexcept {
  return std::visit([](const auto& v) { return v.t_s; }, s);
}
inline SensorId sample_sensor(const SensorSample& s) noexcept { return static_cast<SensorId>(s.index()); }

/// Converts a RawSample; returns false for an unknown sensor id.
inline bool to_sample(const RawSample& r, SensorSample& out) noexcept {
  const Eigen::Vector2d v(r.value[0], r.value[1]);
  Eigen::Matrix2d c;
  c << r.cov[0], r.cov[1], r.cov[2], r.cov[3];
  switch (r.sensor) {
    case SensorId::gnss_position: out = GnssPositionSample{r.t_s, v, c}; return true;
    case SensorId::gnss_heading: out = GnssHeadingSample{r.t_s, r.value[0], r.cov[0]}; return true;
    case SensorId::gnss_velocity: out = GnssVelocitySample{r.t_s, v, c}; return true;
    case SensorId::imu_accel: out = ImuAccelSample{r.t_s, v, c}; return true;
    case SensorId::imu_yaw_rate: out = ImuYawRateSample{r.t_s, r.value[0], r.cov[0]}; return true;
    case SensorId::gss: out = GssSample{r.t_s, v, c}; return true;
    case SensorId::steering: out = SteeringSample{r.t_s, r.value[0]}; return true;
  }
  return false;
}

}  // namespace fsd::estimation
