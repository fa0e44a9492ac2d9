// SPDX-License-Identifier: MIT
#pragma once
// Glue between the simulator and the vehicle EKF (fsd::sim and fsd::estimation never
// include each other). Converts the
// simulated sensor readings into EKF samples, and wraps any driver so that it
// steers on the estimated state while the estimation error is accumulated
// against the ground truth.
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>

#include "fsd/estimation/vehicle_ekf.hpp"
#include "fsd/sim/driver.hpp"
#include "fsd/sim/sensor_suite.hpp"

namespace fsd::closed_loop {

/// RMSE and consistency of the estimate, sampled every control step.
struct EstimationErrors {
  double n = 0, se_vx = 0, se_vy = 0, se_r = 0, se_pos = 0, se_yaw = 0;
  double nees_sum = 0, nees_in_bounds = 0;
  double max_vx_error = 0;
  bool finite = true;

  double rmse_vx() const { return n ? std::sqrt(se_vx / n) : 0.0; }
  double rmse_vy() const { return n ? std::sqrt(se_vy / n) : 0.0; }
  double rmse_r() const { return n ? std::sqrt(se_r / n) : 0.0; }
  double rmse_pos() const { return n ? std::sqrt(se_pos / n) : 0.0; }
  double rmse_yaw() const { return n ? std::sqrt(se_yaw / n) : 0.0; }
  double mean_nees() const { return n ? nees_sum / n : 0.0; }
  /// Fraction of samples with NEES inside the two-sided 95 % chi-square bounds
  /// for 6 degrees of freedom (pose and velocity states).
  double nees_in_bounds_fraction() const { return n ? nees_in_bounds / n : 0.0; }
};

/// Turns the readings of one delivery into EKF samples (time order) and feeds them.
class SensorBridge {
 public:
  explicit SensorBridge(const sim::SensorSuiteOptions& s) : s_(s) {}

  void feed(estimation::VehicleEkf& ekf, const sim::SensorFrame& f, double t_s, double steer_rad) noexcept {
    // The car waits at rest on the start line (AS Ready) before it drives:
    // initialise from the first GNSS fix with zero speed, as the car does.
    if (!ekf.estimate().initialized && !f.gnss.empty()) {
      const auto& g = f.gnss.front();
      (void)ekf.initialize(Pose2d{g.position_m.x(), g.position_m.y(), g.yaw_rad}, g.t_s, 0.0);
    }
    for (const auto& s : convert(f, t_s, steer_rad)) (void)ekf.process(s);
  }

  /// The readings of one delivery as EKF samples in time order (valid until the next call).
  std::span<const estimation::SensorSample> convert(const sim::SensorFrame& f, double t_s, double steer_rad) noexcept {
    using namespace fsd::estimation;
    n_ = 0;
    for (const auto& g : f.gnss) {
      const bool rtk = g.fix == sim::GnssFix::rtk;
      const double sp = rtk ? s_.gnss.position_sigma_m : s_.gnss.degraded_position_sigma_m;
      const double sy = rtk ? s_.gnss.yaw_sigma_rad : s_.gnss.degraded_yaw_sigma_rad;
      const double sv = rtk ? s_.gnss.velocity_sigma_mps : s_.gnss.degraded_velocity_sigma_mps;
      push(GnssPositionSample{g.t_s, g.position_m, Eigen::Matrix2d::Identity() * sp * sp});
      push(GnssHeadingSample{g.t_s, g.yaw_rad, sy * sy});
      // The receiver reports earth-frame velocity; the filter wants it in the
      // vehicle frame (rotated with the measured heading, as on the car).
      const double c = std::cos(g.yaw_rad), s = std::sin(g.yaw_rad);
      const Eigen::Vector2d vb(c * g.velocity_enu_mps.x() + s * g.velocity_enu_mps.y(),
                               -s * g.velocity_enu_mps.x() + c * g.velocity_enu_mps.y());
      push(GnssVelocitySample{g.t_s, vb, Eigen::Matrix2d::Identity() * sv * sv});
    }
    for (const auto& m : f.imu) {
      const double sa = s_.imu.accel_sigma_mps2, sr = s_.imu.yaw_rate_sigma_radps;
      push(ImuAccelSample{m.t_s, m.accel_mps2, Eigen::Matrix2d::Identity() * std::max(sa * sa, 1e-6)});
      push(ImuYawRateSample{m.t_s, m.yaw_rate_radps, std::max(sr * sr, 1e-8)});
    }
    for (const auto& v : f.gss) {
      const double sv = s_.gss.velocity_sigma_mps;
      push(GssSample{v.t_s, v.velocity_mps, Eigen::Matrix2d::Identity() * std::max(sv * sv, 1e-6)});
    }
    push(SteeringSample{t_s, steer_rad});
    std::sort(buf_.begin(), buf_.begin() + static_cast<long>(n_),
              [](const auto& a, const auto& b) { return sample_time(a) < sample_time(b); });
    return {buf_.data(), n_};
  }

 private:
  void push(const estimation::SensorSample& s) noexcept {
    if (n_ < buf_.size()) buf_[n_++] = s;
  }
  sim::SensorSuiteOptions s_;
  std::array<estimation::SensorSample, 128> buf_{};
  std::size_t n_ = 0;
};

/// Wraps a driver: feeds the EKF from the simulated sensors and, when
/// `steer_on_estimate`, hands the driver the estimate instead of the truth.
template <typename Inner>
class EstimatingDriver {
 public:
  EstimatingDriver(Inner& inner, const sim::SensorSuiteOptions& sensors,
                   const estimation::VehicleEkfOptions& ekf_options = {}, bool steer_on_estimate = true,
                   double skip_first_s = 1.0)
      : inner_(inner), bridge_(sensors), ekf_(ekf_options), steer_on_estimate_(steer_on_estimate),
        skip_first_s_(skip_first_s) {}

  sim::VehicleCommand step(const sim::DriverInput& in) {
    if (in.sensors) bridge_.feed(ekf_, *in.sensors, in.t_s, in.truth.steer_rad);
    estimation::VehicleEstimate est;
    if (!ekf_.extrapolate(in.t_s, est) || !est.initialized) return inner_.step(in);
    if (in.t_s >= skip_first_s_) accumulate(in.truth, est);
    if (!steer_on_estimate_) return inner_.step(in);
    sim::DriverInput seen = in;
    seen.truth.pose = est.pose();
    seen.truth.velocity_mps = {est.vx_mps(), est.vy_mps()};
    seen.truth.yaw_rate_radps = est.yaw_rate_radps();
    return inner_.step(seen);
  }
  void request_stop() { inner_.request_stop(); }

  const EstimationErrors& errors() const noexcept { return errors_; }
  const estimation::VehicleEkf& ekf() const noexcept { return ekf_; }
  /// Position error of the latest estimate [m].
  double last_position_error_m() const noexcept { return last_pos_err_; }

 private:
  void accumulate(const sim::TruthSample& t, const estimation::VehicleEstimate& e) {
    Eigen::Matrix<double, 6, 1> d;
    d << e.X_m() - t.pose.x, e.Y_m() - t.pose.y, angle_diff(e.yaw_rad(), t.pose.yaw),
        e.vx_mps() - t.velocity_mps.x(), e.vy_mps() - t.velocity_mps.y(), e.yaw_rate_radps() - t.yaw_rate_radps;
    if (!d.allFinite() || !e.P.allFinite()) {
      errors_.finite = false;
      return;
    }
    errors_.n += 1;
    errors_.se_pos += d[0] * d[0] + d[1] * d[1];
    errors_.se_yaw += d[2] * d[2];
    errors_.se_vx += d[3] * d[3];
    errors_.se_vy += d[4] * d[4];
    errors_.se_r += d[5] * d[5];
    errors_.max_vx_error = std::max(errors_.max_vx_error, std::abs(d[3]));
    last_pos_err_ = std::hypot(d[0], d[1]);
    const Eigen::Matrix<double, 6, 6> P = e.P.topLeftCorner<6, 6>();
    const double nees = d.dot(P.ldlt().solve(d));
    errors_.nees_sum += nees;
    if (nees >= 1.2373 && nees <= 14.449) errors_.nees_in_bounds += 1;  // chi2(6) 2.5 % / 97.5 %
  }

  Inner& inner_;
  SensorBridge bridge_;
  estimation::VehicleEkf ekf_;
  bool steer_on_estimate_;
  double skip_first_s_;
  EstimationErrors errors_;
  double last_pos_err_ = 0.0;
};

}  // namespace fsd::closed_loop
