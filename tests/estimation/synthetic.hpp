// SPDX-License-Identifier: MIT
#pragma once
// Test helper: a ground-truth drive of the blended bicycle (fsd::models,
// integrated with fsd::rk4_step) and noisy synthetic sensors with a fixed seed.
#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "fsd/estimation.hpp"
#include "fsd/models.hpp"

namespace fsd::estimation::test {

/// Truth of the 8-state at one IMU tick.
struct TruthPoint {
  double t_s;
  Eigen::Matrix<double, 8, 1> x;  // X, Y, yaw, vx, vy, r, ax, ay
  double steer_rad;
};

struct DriveOptions {
  double duration_s = 20.0;
  double dt_s = 0.005;        // IMU rate 200 Hz
  double v0_mps = 8.0;
  double steer_amp_rad = 0.12;
  double steer_freq_hz = 0.25;
  double force_amp_N = 500.0;
};

/// A slalom with speed changes, from the blended bicycle (truth a = dv/dt - r x v).
inline std::vector<TruthPoint> drive(const DriveOptions& o = {}) {
  BlendedModeld model{};
  VehicleState<double> x = VehicleState<double>::Zero();
  x[kVx] = o.v0_mps;
  std::vector<TruthPoint> out;
  const int n = static_cast<int>(std::lround(o.duration_s / o.dt_s));
  out.reserve(static_cast<std::size_t>(n + 1));
  for (int k = 0; k <= n; ++k) {
    const double t = k * o.dt_s;
    VehicleInput<double> u;
    u[kSteer] = o.steer_amp_rad * std::sin(2.0 * M_PI * o.steer_freq_hz * t);
    u[kForce] = 150.0 + o.force_amp_N * std::sin(2.0 * M_PI * 0.1 * t);
    const VehicleState<double> xd = model(x, u);
    TruthPoint p;
    p.t_s = t;
    p.steer_rad = u[kSteer];
    p.x << x[kX], x[kY], x[kYaw], x[kVx], x[kVy], x[kYawRate], xd[kVx] - x[kYawRate] * x[kVy],
        xd[kVy] + x[kYawRate] * x[kVx];
    out.push_back(p);
    x = rk4_step(model, x, u, o.dt_s);
  }
  return out;
}

struct SensorNoise {
  double gnss_pos_std_m = 0.02;
  double gnss_heading_std_rad = 0.005;
  double gnss_vel_std_mps = 0.03;
  double imu_accel_std_mps2 = 0.1;
  double imu_yaw_rate_std_radps = 0.005;
  double gss_std_mps = 0.02;
  double gss_x_m = -0.6;
  double gss_y_m = 0.0;
};

/// Samples in arrival (time) order: IMU every tick, GSS and steering every
/// 2nd tick (100 Hz), GNSS every 10th tick (20 Hz).
inline std::vector<SensorSample> sensors(const std::vector<TruthPoint>& truth, unsigned seed,
                                         const SensorNoise& n = {}) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<SensorSample> out;
  out.reserve(truth.size() * 4);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const TruthPoint& p = truth[k];
    const auto& x = p.x;
    if (k % 10 == 0) {
      GnssPositionSample gp;
      gp.t_s = p.t_s;
      gp.position_m = x.head<2>() + n.gnss_pos_std_m * Eigen::Vector2d(g(rng), g(rng));
      gp.cov_m2 = Eigen::Matrix2d::Identity() * n.gnss_pos_std_m * n.gnss_pos_std_m;
      out.emplace_back(gp);
      GnssHeadingSample gh{p.t_s, wrap_angle(x[2] + n.gnss_heading_std_rad * g(rng)),
                           n.gnss_heading_std_rad * n.gnss_heading_std_rad};
      out.emplace_back(gh);
      GnssVelocitySample gv;
      gv.t_s = p.t_s;
      gv.velocity_mps = x.segment<2>(3) + n.gnss_vel_std_mps * Eigen::Vector2d(g(rng), g(rng));
      gv.cov_m2ps2 = Eigen::Matrix2d::Identity() * n.gnss_vel_std_mps * n.gnss_vel_std_mps;
      out.emplace_back(gv);
    }
    ImuAccelSample ia;
    ia.t_s = p.t_s;
    ia.accel_mps2 = x.segment<2>(6) + n.imu_accel_std_mps2 * Eigen::Vector2d(g(rng), g(rng));
    ia.cov_m2ps4 = Eigen::Matrix2d::Identity() * n.imu_accel_std_mps2 * n.imu_accel_std_mps2;
    out.emplace_back(ia);
    out.emplace_back(ImuYawRateSample{p.t_s, x[5] + n.imu_yaw_rate_std_radps * g(rng),
                                      n.imu_yaw_rate_std_radps * n.imu_yaw_rate_std_radps});
    if (k % 2 == 0) {
      GssSample gs;
      gs.t_s = p.t_s;
      gs.velocity_mps = Eigen::Vector2d(x[3] - x[5] * n.gss_y_m, x[4] + x[5] * n.gss_x_m) +
                        n.gss_std_mps * Eigen::Vector2d(g(rng), g(rng));
      gs.cov_m2ps2 = Eigen::Matrix2d::Identity() * n.gss_std_mps * n.gss_std_mps;
      out.emplace_back(gs);
      out.emplace_back(SteeringSample{p.t_s, p.steer_rad});
    }
  }
  return out;
}

/// Filter error x_est - x_true with the heading wrapped.
inline Eigen::Matrix<double, 8, 1> state_error(const Eigen::Matrix<double, 8, 1>& est,
                                               const Eigen::Matrix<double, 8, 1>& truth) {
  Eigen::Matrix<double, 8, 1> e = est - truth;
  e[2] = angle_diff(est[2], truth[2]);
  return e;
}

}  // namespace fsd::estimation::test
