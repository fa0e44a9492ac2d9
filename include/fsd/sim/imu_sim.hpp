// SPDX-License-Identifier: MIT
#pragma once
// IMU at the CG (paper eqs. IMU_a, IMU_r): planar acceleration in the vehicle
// frame (gravity removed) and yaw rate, each = truth + constant bias + white
// Gaussian noise. The bias is configured, not drawn, so a test or a scenario
// knows exactly what the estimator has to cope with.
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "fsd/core/status.hpp"
#include "fsd/sim/sensor_readings.hpp"
#include "fsd/sim/scheduled_sensor.hpp"
#include "fsd/sim/sensor_schedule.hpp"
#include "fsd/sim/sim_random.hpp"
#include "fsd/sim/truth.hpp"

namespace fsd::sim {

struct ImuSimOptions {
  /// 200 Hz, 2 ms latency, no outages.
  ScheduleOptions schedule{.rate_hz = 200.0, .latency_s = 0.002, .first_sample_s = 0.0, .outages = {}};
  double accel_sigma_mps2 = 0.1;         ///< white noise per axis
  double yaw_rate_sigma_radps = 0.005;   ///< white noise
  Eigen::Vector2d accel_bias_mps2 = Eigen::Vector2d::Zero();  ///< constant, vehicle frame
  double yaw_rate_bias_radps = 0.0;      ///< constant

  bool valid(std::string* why = nullptr) const {
    if (!schedule.valid(why, "schedule.")) return false;
    if (!detail::finite_nonneg(accel_sigma_mps2))
      return detail::fail_with(why, "accel_sigma_mps2", " must be finite and >= 0");
    if (!detail::finite_nonneg(yaw_rate_sigma_radps))
      return detail::fail_with(why, "yaw_rate_sigma_radps", " must be finite and >= 0");
    if (!accel_bias_mps2.allFinite()) return detail::fail_with(why, "accel_bias_mps2", " must be finite");
    if (!std::isfinite(yaw_rate_bias_radps)) return detail::fail_with(why, "yaw_rate_bias_radps", " must be finite");
    return true;
  }
};

class ImuSim : public ScheduledSensor<ImuSim, ImuSimOptions> {
 public:
  using Reading = ImuReading;
  static constexpr std::uint64_t kSeedStream = 0x494D55;  // "IMU"

  static constexpr const char* kOptionsName = "ImuSimOptions";

  /// Call every physics step; true when a reading stamped with the exact sample
  /// time was written to `out` (see sensor_schedule.hpp for the timing rules).
  bool poll(const TruthSample& truth, Reading& out) noexcept {
    double t = 0.0;
    if (!schedule_.gate(truth, &t)) return false;
    out.t_s = t;
    out.arrival_s = t + options_.schedule.latency_s;
    out.accel_mps2.x() = truth.accel_mps2.x() + options_.accel_bias_mps2.x() + options_.accel_sigma_mps2 * rng_.normal();
    out.accel_mps2.y() = truth.accel_mps2.y() + options_.accel_bias_mps2.y() + options_.accel_sigma_mps2 * rng_.normal();
    out.yaw_rate_radps =
        truth.yaw_rate_radps + options_.yaw_rate_bias_radps + options_.yaw_rate_sigma_radps * rng_.normal();
    return true;
  }

 private:
  friend class ScheduledSensor<ImuSim, ImuSimOptions>;  // create()
  ImuSim(Options options, std::uint64_t seed) : ScheduledSensor(std::move(options), seed, kSeedStream) {}
};

}  // namespace fsd::sim
