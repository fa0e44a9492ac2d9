// SPDX-License-Identifier: MIT
#pragma once
// Options of the 8-state vehicle EKF. Every field has a documented default.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <string>

#include "fsd/estimation/sensor_samples.hpp"

namespace fsd::estimation {

/// Continuous-time white-noise spectral densities of the process noise
/// eps_X ... eps_a of the paper (independent). The discrete noise of a step dt is
/// Q = diag(q) dt.
struct ProcessNoiseDensity {
  double position_m2ps = 2e-5;      ///< eps_X, eps_Y
  double yaw_rad2ps = 2e-6;         ///< eps_psi
  double velocity_m2ps3 = 1e-3;     ///< eps_v (vx, vy)
  double yaw_rate_rad2ps3 = 0.2;    ///< eps_r: yaw acceleration (random walk, FS-car transients)
  double accel_m2ps5 = 20.0;        ///< eps_a: jerk (random walk, FS-car transients)

  Eigen::Matrix<double, 8, 1> diagonal() const {
    Eigen::Matrix<double, 8, 1> q;
    q << position_m2ps, position_m2ps, yaw_rad2ps, velocity_m2ps3, velocity_m2ps3, yaw_rate_rad2ps3,
        accel_m2ps5, accel_m2ps5;
    return q;
  }
  bool valid(std::string* why = nullptr) const {
    if (!(diagonal().allFinite() && (diagonal().array() >= 0.0).all())) {
      if (why) *why = "process noise densities must be finite and >= 0";
      return false;
    }
    return true;
  }
};

struct VehicleEkfOptions {
  /// Process noise of the rigid-body model (modes with GNSS or GSS).
  ProcessNoiseDensity rigid_body_noise{};
  /// Process noise of the kinematic fallback model (GNSS and GSS lost): vy and r
  /// are tied to the steering angle, so their noise is the model error.
  ProcessNoiseDensity kinematic_noise{2e-5, 2e-6, 0.05, 0.5, 20.0};

  /// Chi-square gate probability per sensor (index = SensorId; steering unused).
  /// 1.0 disables the gate of that sensor.
  std::array<double, kSensorCount> gate_probability{0.999, 0.999, 0.999, 0.999, 0.999, 0.999, 0.999};
  /// A sensor is "available" while its last accepted sample is at most this old [s]
  /// (index = SensorId). Fallback modes switch on these.
  std::array<double, kSensorCount> timeout_s{0.3, 0.3, 0.3, 0.05, 0.05, 0.1, 0.2};

  double oosm_horizon_s = 0.5;      ///< late samples up to this age are fused in time order
  int history_capacity = 1024;      ///< samples kept for re-processing (>= horizon x total rate)
  double max_predict_step_s = 0.01; ///< longer predictions are split into sub-steps
  double max_time_gap_s = 10.0;     ///< a sample further ahead of the filter time is rejected

  double gss_x_m = -0.6;            ///< ground-speed sensor position in the vehicle frame, x
  double gss_y_m = 0.0;             ///< and y
  double gss_stuck_delta_v_mps = 2.0;    ///< GSS constant while the IMU integrates this much: stuck
  double gss_stuck_tolerance_mps = 1e-9; ///< GSS changes smaller than this count as "constant"
  double heading_jump_rad = 0.2;    ///< heading change beyond yaw rate x dt + this: a jump
  /// GNSS position, heading or velocity rejected by the gate with nothing
  /// accepted for this long: the state is reset to the measurement (recovery
  /// after a drift, e.g. from an undetected sensor fault). 0 disables.
  double gnss_reset_after_s = 1.0;

  double lr_m = 0.73;               ///< CG (vehicle origin) to rear axle, kinematic fallback
  double wheelbase_m = 1.53;        ///< wheelbase, kinematic fallback
  double kinematic_relaxation_s = 0.05;  ///< time constant pulling vy, r onto the kinematic values
  /// The kinematic fallback predicts only below this speed. Above it the tyres slip,
  /// the yaw rate is no longer vx tan(d) / L, and fusing the IMU yaw rate through that
  /// model drives vx away (at 24 m/s it reached hundreds of m/s within 1 s); the
  /// rigid body then integrates the IMU until the car is slow again.
  double kinematic_max_speed_mps = 10.0;

  double init_yaw_std_rad = 3.0;          ///< heading std at a GNSS initialisation (unknown)
  double init_speed_std_mps = 2.0;        ///< vx, vy std at a GNSS initialisation
  double init_yaw_rate_std_radps = 0.5;   ///< r std at initialisation
  double init_accel_std_mps2 = 2.0;       ///< ax, ay std at initialisation
  double init_pose_position_std_m = 0.05; ///< position std of initialize(pose)
  double init_pose_yaw_std_rad = 0.02;    ///< heading std of initialize(pose)
  double init_pose_speed_std_mps = 0.05;  ///< speed std of initialize(pose) (car on the line)

  bool valid(std::string* why = nullptr) const {
    auto fail = [&](const char* msg) {
      if (why) *why = msg;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!rigid_body_noise.valid(why) || !kinematic_noise.valid(why)) return false;
    for (double p : gate_probability)
      if (!(p > 0.0 && p <= 1.0)) return fail("gate_probability must be in (0, 1]");
    for (double t : timeout_s)
      if (!pos(t)) return fail("timeout_s must be finite and > 0");
    if (!(std::isfinite(oosm_horizon_s) && oosm_horizon_s >= 0.0))
      return fail("oosm_horizon_s must be finite and >= 0");
    if (history_capacity < 1 || history_capacity > 1000000)
      return fail("history_capacity must be in [1, 1e6]");
    if (!pos(max_predict_step_s)) return fail("max_predict_step_s must be finite and > 0");
    if (!pos(max_time_gap_s)) return fail("max_time_gap_s must be finite and > 0");
    if (max_time_gap_s / max_predict_step_s > 1e5)
      return fail("max_time_gap_s / max_predict_step_s must be <= 1e5 (bounded prediction cost)");
    if (!std::isfinite(gss_x_m) || !std::isfinite(gss_y_m)) return fail("gss_x_m, gss_y_m must be finite");
    if (!pos(gss_stuck_delta_v_mps)) return fail("gss_stuck_delta_v_mps must be finite and > 0");
    if (!(std::isfinite(gss_stuck_tolerance_mps) && gss_stuck_tolerance_mps >= 0.0))
      return fail("gss_stuck_tolerance_mps must be finite and >= 0");
    if (!pos(heading_jump_rad)) return fail("heading_jump_rad must be finite and > 0");
    if (!(std::isfinite(gnss_reset_after_s) && gnss_reset_after_s >= 0.0))
      return fail("gnss_reset_after_s must be finite and >= 0");
    if (!pos(lr_m) || !pos(wheelbase_m) || lr_m >= wheelbase_m)
      return fail("need 0 < lr_m < wheelbase_m");
    if (!pos(kinematic_relaxation_s)) return fail("kinematic_relaxation_s must be finite and > 0");
    if (!pos(kinematic_max_speed_mps)) return fail("kinematic_max_speed_mps must be finite and > 0");
    if (max_predict_step_s > kinematic_relaxation_s)
      return fail("max_predict_step_s must be <= kinematic_relaxation_s (stable fallback model)");
    if (!pos(init_yaw_std_rad) || !pos(init_speed_std_mps) || !pos(init_yaw_rate_std_radps) ||
        !pos(init_accel_std_mps2) || !pos(init_pose_position_std_m) || !pos(init_pose_yaw_std_rad) ||
        !pos(init_pose_speed_std_mps))
      return fail("init_*_std values must be finite and > 0");
    return true;
  }
};

}  // namespace fsd::estimation
