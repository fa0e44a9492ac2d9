// SPDX-License-Identifier: MIT
#pragma once
// Continuous EBS supervision while driving autonomously. Any violated condition that
// persists for debounce_s, an invalid signal, or a late sample triggers the safe
// state: both EBS valves unpowered (brakes applied), latched. The detection latency is
// at most debounce_s + one period, well inside the 200 ms reaction budget (the
// pneumatic build-up time is the rest; see docs/ebs.md). step() is noexcept and
// allocation-free.
#include <array>
#include <string>

#include "fsd/core/status.hpp"
#include "fsd/ebs/checkup.hpp"

namespace fsd::ebs {

struct MonitorOptions {
  SensorSpec tank_sensor{16.0, 0.08, 10.0};
  SensorSpec line_sensor{10.0, 0.05, 6.0};
  SensorSpec brake_sensor{160.0, 0.8, 66.0};
  bool tank_sensor_fitted = true;
  double tank_min_bar = 7.0;   ///< reserve for one full stop on top of the regulated pressure
  double tank_max_bar = 11.0;
  double line_min_bar = 5.6;   ///< below: not enough for 10 m/s^2 with margin
  double line_max_bar = 6.4;
  double line_over_tank_tol_bar = 0.5;
  double brake_released_max_bar = 5.0;  ///< EBS pressure while it should be held off
  double debounce_s = 0.05;
  double max_sample_gap_s = 0.02;  ///< lost or late sensor samples
  bool valid(std::string* why = nullptr) const;
};

struct MonitorOutput {
  ValveCommands valves = ValveCommands::all(true);
  bool triggered = false;
  FailureReason reason = FailureReason::none;
  CircuitId circuit = CircuitId::front;
  double trigger_time_s = 0;
  bool rejected = false;  ///< bad time stamp; state unchanged
};

class DrivingMonitor {
 public:
  static Expected<DrivingMonitor> create(const MonitorOptions& options);
  /// Arms the monitor at t_s (after a passed autonomous check-up).
  void start(double t_s) noexcept;
  MonitorOutput step(double t_s, const SensorVoltages& v) noexcept;
  /// Remote emergency stop / shutdown circuit opened.
  MonitorOutput trigger(double t_s) noexcept;
  const MonitorOutput& last() const noexcept { return out_; }
  const MonitorOptions& options() const noexcept { return o_; }

 private:
  void latch(double t, FailureReason r, CircuitId c) noexcept;
  MonitorOptions o_{};
  MonitorOutput out_{};
  double t_last_ = 0;
  std::array<double, kNumCircuits> violated_since_{-1.0, -1.0};
  std::array<FailureReason, kNumCircuits> violated_reason_{};
};

}  // namespace fsd::ebs
