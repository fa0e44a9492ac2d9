// SPDX-License-Identifier: MIT
#pragma once
// Optical ground-speed sensor (Kistler Correvit class, paper eq. GSS): the
// velocity of its mounting point p_gss in the vehicle frame,
//   v_gss = v_cg + r x p_gss = (vx - r * py, vy + r * px),
// plus white Gaussian noise per axis. Scheduled outages model a wet or
// featureless surface where the optics lose the ground texture.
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

struct GssSimOptions {
  /// 100 Hz, 10 ms latency (CAN), no outages.
  ScheduleOptions schedule{.rate_hz = 100.0, .latency_s = 0.01, .first_sample_s = 0.0, .outages = {}};
  /// Mounting point in the vehicle frame (default = VehicleEkfOptions' gss_x_m, gss_y_m).
  Eigen::Vector2d lever_arm_m = Eigen::Vector2d(-0.6, 0.0);
  double velocity_sigma_mps = 0.02;  ///< white noise per axis

  bool valid(std::string* why = nullptr) const {
    if (!schedule.valid(why, "schedule.")) return false;
    if (!lever_arm_m.allFinite()) return detail::fail_with(why, "lever_arm_m", " must be finite");
    if (!detail::finite_nonneg(velocity_sigma_mps))
      return detail::fail_with(why, "velocity_sigma_mps", " must be finite and >= 0");
    return true;
  }
};

/// Noise-free GSS measurement model: v_cg + r x p (planar cross product).
inline Eigen::Vector2d gss_velocity(const Eigen::Vector2d& v_cg_mps, double yaw_rate_radps,
                                    const Eigen::Vector2d& lever_arm_m) noexcept {
  return {v_cg_mps.x() - yaw_rate_radps * lever_arm_m.y(), v_cg_mps.y() + yaw_rate_radps * lever_arm_m.x()};
}

class GssSim : public ScheduledSensor<GssSim, GssSimOptions> {
 public:
  using Reading = GssReading;
  static constexpr std::uint64_t kSeedStream = 0x475353;  // "GSS"

  static constexpr const char* kOptionsName = "GssSimOptions";

  /// Call every physics step; true when a reading stamped with the exact sample
  /// time was written to `out` (see sensor_schedule.hpp for the timing rules).
  bool poll(const TruthSample& truth, Reading& out) noexcept {
    double t = 0.0;
    if (!schedule_.gate(truth, &t)) return false;
    const Eigen::Vector2d v = gss_velocity(truth.velocity_mps, truth.yaw_rate_radps, options_.lever_arm_m);
    out.t_s = t;
    out.arrival_s = t + options_.schedule.latency_s;
    out.velocity_mps.x() = v.x() + options_.velocity_sigma_mps * rng_.normal();
    out.velocity_mps.y() = v.y() + options_.velocity_sigma_mps * rng_.normal();
    return true;
  }

 private:
  friend class ScheduledSensor<GssSim, GssSimOptions>;  // create()
  GssSim(Options options, std::uint64_t seed) : ScheduledSensor(std::move(options), seed, kSeedStream) {}
};

}  // namespace fsd::sim
