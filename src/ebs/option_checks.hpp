// SPDX-License-Identifier: MIT
#pragma once
// Small helpers the EBS options' valid(why) functions share (internal).
#include <cmath>
#include <string>

#include "fsd/ebs/checkup.hpp"

namespace fsd::ebs::detail {

inline bool pos(double v) { return std::isfinite(v) && v > 0.0; }

inline bool fail_why(std::string* why, const char* msg) {
  if (why) *why = msg;
  return false;
}

/// The steady-state pressure limits the check-up and the driving monitor both
/// enforce on one circuit; `none` when every reading is inside them. Works for
/// any options type with the same threshold fields (CheckupOptions, MonitorOptions).
template <typename Options>
FailureReason steady_violation(const Options& o, const CircuitPressures& p, bool check_brake) noexcept {
  if (o.tank_sensor_fitted && p.tank_bar < o.tank_min_bar) return FailureReason::tank_pressure_low;
  if (o.tank_sensor_fitted && p.tank_bar > o.tank_max_bar) return FailureReason::tank_pressure_high;
  if (p.line_bar < o.line_min_bar) return FailureReason::line_pressure_low;
  if (p.line_bar > o.line_max_bar) return FailureReason::line_pressure_high;
  if (o.tank_sensor_fitted && p.line_bar > p.tank_bar + o.line_over_tank_tol_bar)
    return FailureReason::sensors_inconsistent;
  if (check_brake && p.brake_bar > o.brake_released_max_bar) return FailureReason::brake_not_released;
  return FailureReason::none;
}

}  // namespace fsd::ebs::detail
