// SPDX-License-Identifier: MIT
#pragma once
// Dual-antenna RTK GNSS receiver (paper eqs. GNSS_pos, GNSS_heading, GNSS_vel):
// CG position in ENU, heading from the antenna baseline and earth-frame
// velocity, each with white Gaussian noise. Scheduled degraded intervals
// (RTK correction lost: float/SBAS solution) use larger sigmas and report
// GnssFix::degraded; scheduled outages (tunnel, trees, receiver reset) give
// no reading at all.
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fsd/core/angle.hpp"
#include "fsd/core/status.hpp"
#include "fsd/sim/sensor_readings.hpp"
#include "fsd/sim/scheduled_sensor.hpp"
#include "fsd/sim/sensor_schedule.hpp"
#include "fsd/sim/sim_random.hpp"
#include "fsd/sim/truth.hpp"

namespace fsd::sim {

struct GnssSimOptions {
  /// 20 Hz, 20 ms latency (Novatel PwrPak7D-class receiver), no outages.
  ScheduleOptions schedule{.rate_hz = 20.0, .latency_s = 0.02, .first_sample_s = 0.0, .outages = {}};
  double position_sigma_m = 0.02;            ///< RTK fix, per ENU axis
  double yaw_sigma_rad = deg_to_rad(0.2);    ///< dual-antenna heading
  double velocity_sigma_mps = 0.03;          ///< per ENU axis
  double degraded_position_sigma_m = 0.5;    ///< without RTK corrections, per axis
  double degraded_yaw_sigma_rad = deg_to_rad(1.0);
  double degraded_velocity_sigma_mps = 0.1;
  std::vector<TimeInterval> degraded;        ///< sample times in here are GnssFix::degraded

  bool valid(std::string* why = nullptr) const {
    if (!schedule.valid(why, "schedule.")) return false;
    struct Named {
      double v;
      const char* name;
    };
    for (const Named& n : {Named{position_sigma_m, "position_sigma_m"}, Named{yaw_sigma_rad, "yaw_sigma_rad"},
                           Named{velocity_sigma_mps, "velocity_sigma_mps"},
                           Named{degraded_position_sigma_m, "degraded_position_sigma_m"},
                           Named{degraded_yaw_sigma_rad, "degraded_yaw_sigma_rad"},
                           Named{degraded_velocity_sigma_mps, "degraded_velocity_sigma_mps"}})
      if (!detail::finite_nonneg(n.v)) return detail::fail_with(why, n.name, " must be finite and >= 0");
    return detail::valid_intervals(degraded, "", "degraded", why);
  }
};

class GnssSim : public ScheduledSensor<GnssSim, GnssSimOptions> {
 public:
  using Reading = GnssReading;
  static constexpr std::uint64_t kSeedStream = 0x474E5353;  // "GNSS"

  static constexpr const char* kOptionsName = "GnssSimOptions";

  /// Call every physics step. True when a sample time has been reached (and is
  /// not in an outage): `out` is then overwritten with a reading of `truth`
  /// stamped with the exact sample time.
  bool poll(const TruthSample& truth, Reading& out) noexcept {
    double t = 0.0;
    if (!schedule_.gate(truth, &t)) return false;
    const bool degraded = in_any(options_.degraded, t);
    const double sp = degraded ? options_.degraded_position_sigma_m : options_.position_sigma_m;
    const double sy = degraded ? options_.degraded_yaw_sigma_rad : options_.yaw_sigma_rad;
    const double sv = degraded ? options_.degraded_velocity_sigma_mps : options_.velocity_sigma_mps;
    const double c = std::cos(truth.pose.yaw), s = std::sin(truth.pose.yaw);
    const Eigen::Vector2d v_enu(c * truth.velocity_mps.x() - s * truth.velocity_mps.y(),
                                s * truth.velocity_mps.x() + c * truth.velocity_mps.y());

    out.t_s = t;
    out.arrival_s = t + options_.schedule.latency_s;
    out.fix = degraded ? GnssFix::degraded : GnssFix::rtk;
    out.position_m.x() = truth.pose.x + sp * rng_.normal();
    out.position_m.y() = truth.pose.y + sp * rng_.normal();
    out.yaw_rad = wrap_angle(truth.pose.yaw + sy * rng_.normal());
    out.velocity_enu_mps.x() = v_enu.x() + sv * rng_.normal();
    out.velocity_enu_mps.y() = v_enu.y() + sv * rng_.normal();
    out.position_sigma_m = sp;
    out.yaw_sigma_rad = sy;
    out.velocity_sigma_mps = sv;
    return true;
  }

 private:
  friend class ScheduledSensor<GnssSim, GnssSimOptions>;  // create()
  GnssSim(Options options, std::uint64_t seed) : ScheduledSensor(std::move(options), seed, kSeedStream) {}
};

}  // namespace fsd::sim
