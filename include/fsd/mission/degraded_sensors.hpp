// SPDX-License-Identifier: MIT
#pragma once
// DegradedSensors: what the stack does when the GNSS pose or the ground-speed sensor stops
// arriving. It slows down instead of stopping (a straight-line stop from racing speed
// leaves the track):
//  - GNSS lost in the mapping lap: a speed limit, since the map is being built on a pose
//    that only the cones correct now. Racing laps localise on the frozen map, GNSS or not,
//    so a GNSS loss alone does not slow them (a sudden limit at racing speed brakes the car
//    off its line).
//  - GNSS and GSS lost together: the EKF's speed drifts with the wheels; a lower limit,
//    approached at a comfortable deceleration from the speed the car had (a step down
//    would brake at the friction limit, and the sliding tyres take the speed estimate
//    with them).
// FastSLAM's motion noise is scaled too: without the GNSS pose the cones alone must pull
// the pose back (wider noise when racing, and when mapping without the GSS); with it the
// particle cloud must stay wide enough to follow the RTK pose (racing and the map-building
// lap: a cloud narrower than one step of the velocity error collapses its weights).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <variant>

#include "fsd/core/assert.hpp"
#include "fsd/core/option_check.hpp"
#include "fsd/core/status.hpp"
#include "fsd/estimation/sensor_samples.hpp"

namespace fsd::mission {

struct DegradedSensorOptions {
  double gnss_lost_after_s = 0.5;    ///< no GNSS position for this long: GNSS lost [s]
  double gss_lost_after_s = 0.3;     ///< no GSS sample for this long: GSS lost [s]
  double gnss_lost_speed_mps = 10.0;  ///< mapping-lap speed limit while the GNSS is lost [m/s]
  double both_lost_speed_mps = 5.0;  ///< speed limit while GNSS and GSS are both lost [m/s]
  double decel_mps2 = 4.0;           ///< the both-lost limit is approached at this deceleration [m/s^2]
  double gnss_lost_slam_noise_scale = 10.0;  ///< FastSLAM motion-noise scale without the GNSS (racing; mapping without GSS)
  double racing_slam_noise_scale = 3.0;      ///< motion-noise scale racing with the GNSS
  double mapping_slam_noise_scale = 3.0;     ///< motion-noise scale in a map-building lap with the GNSS

  bool valid(std::string* why) const {
    return OptionCheck(why, "degraded.")
        .positive("gnss_lost_after_s", gnss_lost_after_s)
        .positive("gss_lost_after_s", gss_lost_after_s)
        .positive("gnss_lost_speed_mps", gnss_lost_speed_mps)
        .positive("both_lost_speed_mps", both_lost_speed_mps)
        .positive("decel_mps2", decel_mps2)
        .at_least("gnss_lost_slam_noise_scale", gnss_lost_slam_noise_scale, 1.0)
        .at_least("racing_slam_noise_scale", racing_slam_noise_scale, 1.0)
        .at_least("mapping_slam_noise_scale", mapping_slam_noise_scale, 1.0)
        .ok();
  }
};

/// What the driver is told about the sensors.
enum class DegradedMode : std::uint8_t {
  none,
  gnss_lost_slowed,       ///< mapping lap without the GNSS: slowed down
  gnss_lost_localising,   ///< racing without the GNSS: localising on the map
  gnss_and_gss_lost,      ///< both lost: slowed down
};

constexpr const char* to_reason(DegradedMode m) noexcept {
  switch (m) {
    case DegradedMode::none: return "";
    case DegradedMode::gnss_lost_slowed: return "GNSS lost: slowed down";
    case DegradedMode::gnss_lost_localising: return "GNSS lost: localising on the map";
    case DegradedMode::gnss_and_gss_lost: return "GNSS and GSS lost: slowed down";
  }
  return "";
}

class DegradedSensors {
 public:
  static constexpr double kNoLimit = 1e9;  ///< speed "limit" when nothing is lost [m/s]

  /// Invalid options are an error naming the field.
  static Expected<DegradedSensors> create(const DegradedSensorOptions& o) {
    std::string why;
    if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "DegradedSensorOptions: " + why);
    return DegradedSensors(o);
  }
  /// `o` must be valid (FSD_ASSERT; AutonomousSystem builds the part from options it has
  /// checked). For other options use create(), which says what is wrong.
  explicit DegradedSensors(const DegradedSensorOptions& o = {}) : o_(o) {
    FSD_ASSERT(o.valid(nullptr), "invalid DegradedSensorOptions (use DegradedSensors::create to get the reason)");
  }

  /// Every sample as it arrives: the times of the last GNSS position and GSS sample.
  void observe(const estimation::SensorSample& s) noexcept {
    if (const auto* p = std::get_if<estimation::GnssPositionSample>(&s); p && std::isfinite(p->t_s))
      last_gnss_t_ = std::max(last_gnss_t_, p->t_s);
    else if (const auto* g = std::get_if<estimation::GssSample>(&s); g && std::isfinite(g->t_s))
      last_gss_t_ = std::max(last_gss_t_, g->t_s);
  }
  /// Once per step while the car drives: what is lost at time t, and the speed limit
  /// dt after the previous step for a car at speed v (mapping: in the mapping lap).
  void update(double t, double v, double dt, bool mapping) noexcept {
    gnss_lost_ = t - last_gnss_t_ > o_.gnss_lost_after_s;
    gss_lost_ = t - last_gss_t_ > o_.gss_lost_after_s;
    limit_ = gnss_lost_ && gss_lost_ ? ramp_down(o_.both_lost_speed_mps, v, dt)
             : gnss_lost_ && mapping ? o_.gnss_lost_speed_mps
                                     : kNoLimit;
    mode_ = !gnss_lost_ ? DegradedMode::none
            : gss_lost_ ? DegradedMode::gnss_and_gss_lost
            : mapping   ? DegradedMode::gnss_lost_slowed
                        : DegradedMode::gnss_lost_localising;
  }
  bool gnss_lost() const noexcept { return gnss_lost_; }
  bool gss_lost() const noexcept { return gss_lost_; }
  DegradedMode mode() const noexcept { return mode_; }
  double speed_limit_mps() const noexcept { return limit_; }

  /// FastSLAM's motion-noise scale for the current losses (racing / mapping: the phase;
  /// building_map: a mapping lap that builds the map the later laps use).
  double slam_noise_scale(bool racing, bool mapping, bool building_map) const noexcept {
    if (gnss_lost_) return racing || (mapping && gss_lost_) ? o_.gnss_lost_slam_noise_scale : 1.0;
    return racing ? o_.racing_slam_noise_scale : building_map ? o_.mapping_slam_noise_scale : 1.0;
  }

 private:
  /// The limit dt later: at once when raised; otherwise down from the current limit (or
  /// from the car's speed when a limit starts) at decel_mps2.
  double ramp_down(double target, double v, double dt) const noexcept {
    // A speed that is not finite (the step that raises estimator_invalid) starts at the target.
    const double start = std::isfinite(v) ? std::max(v, target) : target;
    const double from = limit_ >= kNoLimit ? start : limit_;
    return std::max(target, from - o_.decel_mps2 * std::max(dt, 0.0));
  }

  DegradedSensorOptions o_;
  double last_gnss_t_ = -1e9, last_gss_t_ = -1e9;
  bool gnss_lost_ = false, gss_lost_ = false;
  DegradedMode mode_ = DegradedMode::none;
  double limit_ = kNoLimit;
};

}  // namespace fsd::mission
