// SPDX-License-Identifier: MIT
#pragma once
// The AS start sequence a simulated run goes through before it starts at t = 0: ASMS on,
// EBS armed and the mission selected (the AS enters Ready), Go once the rules' time in
// Ready has passed (Driving), and the hold after entering Driving. The times come from
// the stack's own state machine options, so the car may move exactly at t = 0, as with
// the drivers that have no AS.
#include <algorithm>
#include <cstdint>

#include "fsd/mission/as_state_machine.hpp"

namespace fsd::closed_loop {

struct AsStartTimes {
  double ready_s = 0.0;  ///< ASMS on, EBS armed, mission selected [s, before t = 0: < 0]
  double go_s = 0.0;     ///< the remote Go [s, <= 0]
};

/// Ready at -(ready_min_s + driving_hold_s), Go at -driving_hold_s.
constexpr AsStartTimes as_start_times(const mission::AsStateMachineOptions& o) noexcept {
  return {-(o.ready_min_s + o.driving_hold_s), -o.driving_hold_s};
}

/// The same on a loop ticking every period_ns whose clock reads t_ns * 1e-9 s, simulated
/// t = 0 at zero_ns: each time moved back to a whole number of periods (so Go and the first
/// tick fall on ticks), and one period further where rounding those seconds would cut a
/// wait short (the state machine compares the seconds).
struct AsStartTicks {
  std::int64_t ready_before_ns = 0;  ///< the first tick, this long before t = 0
  std::int64_t go_before_ns = 0;     ///< Go from this long before t = 0
};

/// Whether the state machine, stepped once per tick, Ready at the first tick and Go from
/// the Go tick on, may move at t = 0 (the ticks in between change nothing).
inline bool starts_on_time(const mission::AsStateMachineOptions& o, const AsStartTicks& k, std::int64_t zero_ns) {
  mission::AsStateMachine m(o);
  mission::AsInputs in;
  in.asms_on = in.ebs_armed = in.mission_selected = true;
  const std::int64_t ticks[3] = {zero_ns - k.ready_before_ns, zero_ns - k.go_before_ns, zero_ns};
  bool may_move = false;
  for (int i = 0; i < 3; ++i) {
    if (i > 0 && ticks[i] == ticks[i - 1]) continue;
    in.t_s = static_cast<double>(ticks[i]) * 1e-9;
    in.go = ticks[i] >= ticks[1];
    may_move = m.step(in).may_move;
  }
  return may_move;
}

inline AsStartTicks as_start_ticks(const mission::AsStateMachineOptions& o, std::int64_t period_ns,
                                   std::int64_t zero_ns = 0) {
  auto whole_periods = [period_ns](double s) {
    const auto ns = static_cast<std::int64_t>(s * 1e9 + 0.5);
    return (ns + period_ns - 1) / period_ns * period_ns;
  };
  AsStartTicks k;
  k.go_before_ns = whole_periods(o.driving_hold_s);
  // At least one tick in Ready: the state machine enters it at one step, takes Go at a later one.
  k.ready_before_ns = k.go_before_ns + std::max(period_ns, whole_periods(o.ready_min_s));
  for (int extra = 0; extra < 2 && !starts_on_time(o, k, zero_ns); ++extra) {
    k.go_before_ns += period_ns;  // a longer hold, and as much more before Go
    k.ready_before_ns += 2 * period_ns;
  }
  return k;
}

}  // namespace fsd::closed_loop
