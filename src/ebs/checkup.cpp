// SPDX-License-Identifier: MIT
#include "fsd/ebs/checkup.hpp"

#include "option_checks.hpp"

#include <cmath>

namespace fsd::ebs {
namespace {
using detail::fail_why;
using detail::pos;

constexpr std::size_t kSlotSteady = 0;
constexpr std::size_t kSlotOther = 1;   // +circuit
constexpr std::size_t kSlotLost = 3;    // +circuit
constexpr std::size_t kSlotTank = 5;    // +circuit

}  // namespace

std::string_view to_string(StartMode m) noexcept {
  switch (m) {
    case StartMode::manual: return "manual";
    case StartMode::autonomous: return "autonomous";
  }
  return "unknown_start_mode";
}

std::string_view to_string(CheckupStep s) noexcept {
  switch (s) {
    case CheckupStep::vent_check: return "vent_check";
    case CheckupStep::pressurise: return "pressurise";
    case CheckupStep::leak_test: return "leak_test";
    case CheckupStep::front_only: return "front_only";
    case CheckupStep::rear_only: return "rear_only";
    case CheckupStep::both: return "both";
    case CheckupStep::passed: return "passed";
    case CheckupStep::failed: return "failed";
  }
  return "unknown_step";
}

std::string_view to_string(FailureReason r) noexcept {
  switch (r) {
    case FailureReason::none: return "none";
    case FailureReason::sensor_out_of_range: return "sensor_out_of_range";
    case FailureReason::not_pressure_free: return "not_pressure_free";
    case FailureReason::tank_pressure_low: return "tank_pressure_low";
    case FailureReason::tank_pressure_high: return "tank_pressure_high";
    case FailureReason::line_pressure_low: return "line_pressure_low";
    case FailureReason::line_pressure_high: return "line_pressure_high";
    case FailureReason::sensors_inconsistent: return "sensors_inconsistent";
    case FailureReason::brake_not_released: return "brake_not_released";
    case FailureReason::leak_detected: return "leak_detected";
    case FailureReason::brake_too_slow: return "brake_too_slow";
    case FailureReason::other_circuit_braked: return "other_circuit_braked";
    case FailureReason::brake_pressure_lost: return "brake_pressure_lost";
    case FailureReason::no_line_pressure_dip: return "no_line_pressure_dip";
    case FailureReason::line_not_recovered: return "line_not_recovered";
    case FailureReason::release_too_slow: return "release_too_slow";
    case FailureReason::samples_late: return "samples_late";
    case FailureReason::external_trigger: return "external_trigger";
  }
  return "unknown_reason";
}

bool CheckupOptions::valid(std::string* why) const {
  for (const SensorSpec* s : {&tank_sensor, &line_sensor, &brake_sensor})
    if (!s->valid(why)) return false;
  if (!pos(period_s)) return fail_why(why, "period_s must be finite and > 0");
  if (!(std::isfinite(debounce_s) && debounce_s >= 0.0))
    return fail_why(why, "debounce_s must be finite and >= 0");
  if (!pos(pressure_free_bar) || !pos(vent_hold_s) || !(vent_timeout_s > vent_hold_s))
    return fail_why(why, "manual check: pressure_free_bar, vent_hold_s > 0 and vent_timeout_s > vent_hold_s");
  if (!(pos(tank_min_bar) && tank_max_bar > tank_min_bar && std::isfinite(tank_max_bar)))
    return fail_why(why, "need 0 < tank_min_bar < tank_max_bar");
  if (!(pos(line_min_bar) && line_max_bar > line_min_bar && std::isfinite(line_max_bar)))
    return fail_why(why, "need 0 < line_min_bar < line_max_bar");
  if (!(std::isfinite(line_over_tank_tol_bar) && line_over_tank_tol_bar >= 0.0))
    return fail_why(why, "line_over_tank_tol_bar must be finite and >= 0");
  if (!(pos(brake_released_max_bar) && brake_applied_min_bar > brake_released_max_bar &&
        std::isfinite(brake_applied_min_bar)))
    return fail_why(why, "need 0 < brake_released_max_bar < brake_applied_min_bar");
  if (!pos(pressurise_hold_s) || !(pressurise_timeout_s > pressurise_hold_s))
    return fail_why(why, "need 0 < pressurise_hold_s < pressurise_timeout_s");
  if (!pos(leak_test_s) || !pos(max_drop_rate_barps))
    return fail_why(why, "leak_test_s and max_drop_rate_barps must be > 0");
  if (!pos(build_timeout_s) || !pos(recover_margin_s) ||
      !(hold_s >= build_timeout_s + recover_margin_s) ||
      !(both_hold_s >= build_timeout_s + recover_margin_s) || !std::isfinite(hold_s) ||
      !std::isfinite(both_hold_s))
    return fail_why(why, "need hold_s, both_hold_s >= build_timeout_s + recover_margin_s > 0");
  if (!pos(min_line_dip_bar)) return fail_why(why, "min_line_dip_bar must be > 0");
  if (!pos(release_timeout_s)) return fail_why(why, "release_timeout_s must be > 0");
  return true;
}

std::array<CircuitPressures, kNumCircuits> decode(const SensorVoltages& v, const SensorSpec& tank,
                                                  const SensorSpec& line,
                                                  const SensorSpec& brake,
                                                  bool tank_fitted) noexcept {
  std::array<CircuitPressures, kNumCircuits> p{};
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    p[c].tank_bar = tank_fitted ? tank.to_bar(v[c].tank_V) : 0.0;
    p[c].line_bar = line.to_bar(v[c].line_V);
    p[c].brake_bar = brake.to_bar(v[c].brake_V);
  }
  return p;
}

Expected<CheckupSequence> CheckupSequence::create(const CheckupOptions& options, StartMode mode) {
  std::string why;
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "CheckupOptions: " + why);
  if (mode != StartMode::manual && mode != StartMode::autonomous)
    return Status(StatusCode::invalid_argument, "unknown StartMode value");
  CheckupSequence s;
  s.o_ = options;
  s.mode_ = mode;
  s.reset(0.0);
  s.started_ = false;
  return s;
}

void CheckupSequence::reset(double t) noexcept {
  started_ = true;
  t_last_ = t;
  out_ = CheckupOutput{};
  last_reason_ = FailureReason::none;
  last_circuit_ = CircuitId::front;
  slope_ = {};
  enter(mode_ == StartMode::manual ? CheckupStep::vent_check : CheckupStep::pressurise, t);
}

void CheckupSequence::enter(CheckupStep s, double t) noexcept {
  out_.step = s;
  t_step_ = t;
  t_phase_ = t;
  phase_ = Phase::apply;
  ok_since_ = -1.0;
  violated_since_.fill(-1.0);
  line_start_.fill(0.0);
  line_min_.fill(1e300);
  in_band_since_.fill(-1.0);
  reached_.fill(false);
  baseline_set_ = false;
  // Valves: manual mode leaves them unpowered (as when driving manually); the
  // autonomous sequence holds the EBS off except where a brake test applies it.
  out_.valves = ValveCommands::all(mode_ == StartMode::autonomous);
}

void CheckupSequence::fail(FailureReason r, CircuitId c) noexcept {
  out_.failed_in = out_.step;
  out_.step = CheckupStep::failed;
  out_.reason = r;
  out_.circuit = c;
  // Safe state: EBS valves unpowered (brakes applied if there is pressure).
  out_.valves = ValveCommands::all(false);
}

bool CheckupSequence::persistent(bool violated, double t, std::size_t slot) noexcept {
  if (!violated) {
    violated_since_[slot] = -1.0;
    return false;
  }
  if (violated_since_[slot] < 0.0) violated_since_[slot] = t;
  return t - violated_since_[slot] >= o_.debounce_s;
}

bool CheckupSequence::steady_conditions(double, const std::array<CircuitPressures, kNumCircuits>& p,
                                        bool check_brake, FailureReason* r,
                                        CircuitId* circuit) noexcept {
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    const auto id = static_cast<CircuitId>(c);
    const FailureReason bad = detail::steady_violation(o_, p[c], check_brake);
    if (bad != FailureReason::none) {
      *r = bad;
      *circuit = id;
      return false;
    }
  }
  return true;
}

CheckupOutput CheckupSequence::step(double t, const SensorVoltages& v) noexcept {
  if (!std::isfinite(t) || (started_ && t < t_last_)) {
    CheckupOutput rej = out_;
    rej.rejected = true;
    return rej;
  }
  if (!started_) reset(t);
  out_.rejected = false;
  t_last_ = t;
  if (out_.done()) return out_;
  const auto p = decode(v, o_.tank_sensor, o_.line_sensor, o_.brake_sensor, o_.tank_sensor_fitted);
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    if (std::isnan(p[c].tank_bar) || std::isnan(p[c].line_bar) || std::isnan(p[c].brake_bar)) {
      fail(FailureReason::sensor_out_of_range, static_cast<CircuitId>(c));
      return out_;
    }
  }
  switch (out_.step) {
    case CheckupStep::vent_check: step_vent_check(t, p); return out_;
    case CheckupStep::pressurise: step_pressurise(t, p); return out_;
    case CheckupStep::leak_test: step_leak_test(t, p); return out_;
    case CheckupStep::front_only:
    case CheckupStep::rear_only:
    case CheckupStep::both: step_brake_test(t, p); return out_;
    case CheckupStep::passed:
    case CheckupStep::failed: return out_;
  }
  return out_;
}

void CheckupSequence::step_vent_check(double t, const Pressures& p) noexcept {
  bool free = true;
  for (std::size_t c = 0; c < kNumCircuits && free; ++c) {
    if (p[c].line_bar >= o_.pressure_free_bar ||
        (o_.tank_sensor_fitted && p[c].tank_bar >= o_.pressure_free_bar)) {
      free = false;
      last_circuit_ = static_cast<CircuitId>(c);
    }
  }
  if (free) {
    if (ok_since_ < 0.0) ok_since_ = t;
    if (t - ok_since_ >= o_.vent_hold_s) {
      enter(CheckupStep::passed, t);
      return;
    }
  } else {
    ok_since_ = -1.0;
  }
  if (t - t_step_ >= o_.vent_timeout_s) fail(FailureReason::not_pressure_free, last_circuit_);
}

void CheckupSequence::step_pressurise(double t, const Pressures& p) noexcept {
  FailureReason r = FailureReason::none;
  CircuitId c = CircuitId::front;
  if (steady_conditions(t, p, true, &r, &c)) {
    if (ok_since_ < 0.0) ok_since_ = t;
    if (t - ok_since_ >= o_.pressurise_hold_s) {
      enter(CheckupStep::leak_test, t);
      return;
    }
  } else {
    ok_since_ = -1.0;
    last_reason_ = r;
    last_circuit_ = c;
  }
  if (t - t_step_ >= o_.pressurise_timeout_s) fail(last_reason_, last_circuit_);
}

void CheckupSequence::step_leak_test(double t, const Pressures& p) noexcept {
  FailureReason r = FailureReason::none;
  CircuitId c = CircuitId::front;
  const bool ok = steady_conditions(t, p, true, &r, &c);
  if (persistent(!ok, t, kSlotSteady)) {
    fail(r, c);
    return;
  }
  const double tr = t - t_step_;
  for (std::size_t k = 0; k < kNumCircuits; ++k) {
    if (o_.tank_sensor_fitted) slope_[k][0].add(tr, p[k].tank_bar);
    slope_[k][1].add(tr, p[k].line_bar);
  }
  if (tr < o_.leak_test_s) return;
  for (std::size_t k = 0; k < kNumCircuits; ++k) {
    const bool tank_leak = o_.tank_sensor_fitted && slope_[k][0].slope() < -o_.max_drop_rate_barps;
    if (tank_leak || slope_[k][1].slope() < -o_.max_drop_rate_barps) {
      fail(FailureReason::leak_detected, static_cast<CircuitId>(k));
      return;
    }
  }
  enter(CheckupStep::front_only, t);
}

void CheckupSequence::step_brake_test(double t, const Pressures& p) noexcept {
  if (phase_ == Phase::release) {
    step_brake_release(t, p);
    return;
  }
  std::array<bool, kNumCircuits> tested{};
  tested[0] = out_.step != CheckupStep::rear_only;
  tested[1] = out_.step != CheckupStep::front_only;
  const double hold = out_.step == CheckupStep::both ? o_.both_hold_s : o_.hold_s;

  for (std::size_t c = 0; c < kNumCircuits; ++c) out_.valves.energised[c] = !tested[c];
  if (!baseline_set_) {  // first sample, valves still closed: baseline line pressure
    for (std::size_t c = 0; c < kNumCircuits; ++c) line_start_[c] = p[c].line_bar;
    baseline_set_ = true;
  }
  if (!watch_brake_test_circuits(t, p, tested)) return;
  if (phase_ == Phase::apply && !check_brake_build(t, tested)) return;
  if (phase_ == Phase::hold && t - t_step_ >= hold) end_brake_hold(t, tested);
}

void CheckupSequence::step_brake_release(double t, const Pressures& p) noexcept {
  out_.valves = ValveCommands::all(true);
  bool released = true;
  for (std::size_t c = 0; c < kNumCircuits; ++c)
    if (p[c].brake_bar > o_.brake_released_max_bar) {
      released = false;
      last_circuit_ = static_cast<CircuitId>(c);
    }
  if (released) {
    const CheckupStep next = out_.step == CheckupStep::front_only  ? CheckupStep::rear_only
                             : out_.step == CheckupStep::rear_only ? CheckupStep::both
                                                                   : CheckupStep::passed;
    enter(next, t);
  } else if (t - t_phase_ >= o_.release_timeout_s) {
    fail(FailureReason::release_too_slow, last_circuit_);
  }
}

bool CheckupSequence::watch_brake_test_circuits(double t, const Pressures& p,
                                                const Circuits& tested) noexcept {
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    const auto id = static_cast<CircuitId>(c);
    if (o_.tank_sensor_fitted && persistent(p[c].tank_bar < o_.tank_min_bar, t, kSlotTank + c)) {
      fail(FailureReason::tank_pressure_low, id);
      return false;
    }
    if (!tested[c]) {
      if (persistent(p[c].brake_bar > o_.brake_released_max_bar, t, kSlotOther + c)) {
        fail(FailureReason::other_circuit_braked, id);
        return false;
      }
      continue;
    }
    line_min_[c] = std::min(line_min_[c], p[c].line_bar);
    const bool in_band = p[c].line_bar >= o_.line_min_bar && p[c].line_bar <= o_.line_max_bar;
    if (!in_band) in_band_since_[c] = -1.0;
    else if (in_band_since_[c] < 0.0) in_band_since_[c] = t;
    if (p[c].brake_bar >= o_.brake_applied_min_bar) reached_[c] = true;
    if (phase_ == Phase::hold &&
        persistent(p[c].brake_bar < o_.brake_applied_min_bar, t, kSlotLost + c)) {
      fail(FailureReason::brake_pressure_lost, id);
      return false;
    }
  }
  return true;
}

bool CheckupSequence::check_brake_build(double t, const Circuits& tested) noexcept {
  bool all = true;
  for (std::size_t c = 0; c < kNumCircuits; ++c)
    if (tested[c] && !reached_[c]) {
      all = false;
      last_circuit_ = static_cast<CircuitId>(c);
    }
  if (all) {
    phase_ = Phase::hold;
  } else if (t - t_step_ > o_.build_timeout_s) {
    fail(FailureReason::brake_too_slow, last_circuit_);
    return false;
  }
  return true;
}

void CheckupSequence::end_brake_hold(double t, const Circuits& tested) noexcept {
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    if (!tested[c]) continue;
    const auto id = static_cast<CircuitId>(c);
    if (line_start_[c] - line_min_[c] < o_.min_line_dip_bar) {
      fail(FailureReason::no_line_pressure_dip, id);
      return;
    }
    if (in_band_since_[c] < 0.0 || t - in_band_since_[c] < o_.recover_margin_s) {
      fail(FailureReason::line_not_recovered, id);
      return;
    }
  }
  phase_ = Phase::release;
  t_phase_ = t;
  out_.valves = ValveCommands::all(true);
}

}  // namespace fsd::ebs
