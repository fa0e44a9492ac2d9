// SPDX-License-Identifier: MIT
#pragma once
// Inspection: the car stands on jacks; the stack shows that it commands the actuators —
// a sine sweep of the steering and a small constant drive force that spins the wheels —
// for the mission's duration, then AS Finished.
#include <cmath>
#include <numbers>
#include <string>

#include "fsd/core/option_check.hpp"
#include "fsd/models/vehicle_params.hpp"

namespace fsd::mission {

struct InspectionOptions {
  double steer_fraction = 0.8;     ///< sweep amplitude / the car's maximum steering angle
  double sweep_period_s = 5.0;     ///< [s]
  double spin_force_N = 100.0;     ///< drive force that spins the wheels [N]

  bool valid(const VehicleParams& car, std::string* why) const {
    return OptionCheck(why, "inspection.")
        .in_range("steer_fraction", steer_fraction, 0.0, 1.0)
        .positive("sweep_period_s", sweep_period_s)
        .in_range("spin_force_N", spin_force_N, 0.0, car.max_drive_force_N)
        .ok();
  }
};

struct InspectionCommand {
  double steer_rad = 0.0;
  double force_N = 0.0;
};

/// The command `t_s` after the start.
inline InspectionCommand inspection_command(const InspectionOptions& o, const VehicleParams& car, double t_s) noexcept {
  const double w = 2.0 * std::numbers::pi / o.sweep_period_s;
  return {o.steer_fraction * car.max_steer_rad * std::sin(w * t_s), o.spin_force_N};
}

}  // namespace fsd::mission
