// SPDX-License-Identifier: MIT
#include "fsd/ebs/monitor.hpp"

#include "option_checks.hpp"

#include <cmath>

namespace fsd::ebs {
namespace {
using detail::fail_why;
using detail::pos;
}  // namespace

bool MonitorOptions::valid(std::string* why) const {
  for (const SensorSpec* s : {&tank_sensor, &line_sensor, &brake_sensor})
    if (!s->valid(why)) return false;
  if (!(pos(tank_min_bar) && tank_max_bar > tank_min_bar && std::isfinite(tank_max_bar)))
    return fail_why(why, "need 0 < tank_min_bar < tank_max_bar");
  if (!(pos(line_min_bar) && line_max_bar > line_min_bar && std::isfinite(line_max_bar)))
    return fail_why(why, "need 0 < line_min_bar < line_max_bar");
  if (!(std::isfinite(line_over_tank_tol_bar) && line_over_tank_tol_bar >= 0.0))
    return fail_why(why, "line_over_tank_tol_bar must be finite and >= 0");
  if (!pos(brake_released_max_bar)) return fail_why(why, "brake_released_max_bar must be > 0");
  if (!(std::isfinite(debounce_s) && debounce_s >= 0.0 && debounce_s < 0.2))
    return fail_why(why, "debounce_s must be in [0, 0.2) s (reaction budget is 200 ms)");
  if (!(pos(max_sample_gap_s) && max_sample_gap_s < 0.2))
    return fail_why(why, "max_sample_gap_s must be in (0, 0.2) s");
  return true;
}

Expected<DrivingMonitor> DrivingMonitor::create(const MonitorOptions& options) {
  std::string why;
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "MonitorOptions: " + why);
  DrivingMonitor m;
  m.o_ = options;
  return m;
}

void DrivingMonitor::start(double t) noexcept {
  out_ = MonitorOutput{};
  t_last_ = t;
  violated_since_ = {-1.0, -1.0};
}

void DrivingMonitor::latch(double t, FailureReason r, CircuitId c) noexcept {
  if (out_.triggered) return;
  out_.triggered = true;
  out_.reason = r;
  out_.circuit = c;
  out_.trigger_time_s = t;
  out_.valves = ValveCommands::all(false);
}

MonitorOutput DrivingMonitor::trigger(double t) noexcept {
  latch(t, FailureReason::external_trigger, CircuitId::front);
  return out_;
}

MonitorOutput DrivingMonitor::step(double t, const SensorVoltages& v) noexcept {
  if (!std::isfinite(t) || t < t_last_) {
    MonitorOutput rej = out_;
    rej.rejected = true;
    return rej;
  }
  out_.rejected = false;
  if (out_.triggered) {
    t_last_ = t;
    return out_;
  }
  if (t - t_last_ > o_.max_sample_gap_s) {
    latch(t, FailureReason::samples_late, CircuitId::front);
    t_last_ = t;
    return out_;
  }
  t_last_ = t;
  const auto p = decode(v, o_.tank_sensor, o_.line_sensor, o_.brake_sensor, o_.tank_sensor_fitted);
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    const auto id = static_cast<CircuitId>(c);
    if (std::isnan(p[c].tank_bar) || std::isnan(p[c].line_bar) || std::isnan(p[c].brake_bar)) {
      latch(t, FailureReason::sensor_out_of_range, id);  // no debounce for a dead signal
      return out_;
    }
    const FailureReason bad = detail::steady_violation(o_, p[c], /*check_brake=*/true);
    if (bad == FailureReason::none) {
      violated_since_[c] = -1.0;
      continue;
    }
    if (violated_since_[c] < 0.0) violated_since_[c] = t;
    violated_reason_[c] = bad;
    if (t - violated_since_[c] >= o_.debounce_s) {
      latch(t, bad, id);
      return out_;
    }
  }
  return out_;
}

}  // namespace fsd::ebs
