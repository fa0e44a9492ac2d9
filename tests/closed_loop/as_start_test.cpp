// SPDX-License-Identifier: MIT
// The AS start sequence a simulated run goes through before t = 0 (fsd/closed_loop/as_start.hpp)
// and the two drivers that run it (StackDriver, RecordingStackDriver): the times come from the
// stack's AsStateMachineOptions, checked against the state machine itself: the car may move at
// t = 0, not before, for the rules' times and for others.
#include <gtest/gtest.h>

#include <vector>

#include "fsd/car/can_io.hpp"
#include "fsd/closed_loop/as_start.hpp"
#include "fsd/closed_loop/recording_stack_driver.hpp"
#include "fsd/closed_loop/stack_driver.hpp"
#include "fsd/mission/as_state_machine.hpp"

namespace fsd::closed_loop {
namespace {

mission::AsStateMachineOptions as_options(double ready_min_s, double driving_hold_s) {
  mission::AsStateMachineOptions o;
  o.ready_min_s = ready_min_s;
  o.driving_hold_s = driving_hold_s;
  return o;
}

const std::vector<mission::AsStateMachineOptions> kOptions = {
    as_options(5.0, 3.0), as_options(2.0, 0.5), as_options(0.0, 0.0), as_options(6.0, 4.0), as_options(1.25, 7.5)};

/// The state machine through the start sequence, then stepped at t_end: may it move?
bool may_move_at(const mission::AsStateMachineOptions& o, const AsStartTimes& s, double t_end) {
  mission::AsStateMachine m(o);
  mission::AsInputs in;
  in.asms_on = in.ebs_armed = in.mission_selected = true;
  in.t_s = s.ready_s;
  (void)m.step(in);
  in.go = true;
  in.t_s = s.go_s;
  (void)m.step(in);
  in.t_s = t_end;
  return m.step(in).may_move;
}

TEST(AsStart, TheRulesTimesStartEightAndThreeSecondsBeforeZero) {
  const AsStartTimes s = as_start_times(as_options(5.0, 3.0));
  EXPECT_EQ(s.ready_s, -8.0);
  EXPECT_EQ(s.go_s, -3.0);
  const AsStartTimes t = as_start_times(as_options(2.0, 0.5));
  EXPECT_EQ(t.ready_s, -2.5);
  EXPECT_EQ(t.go_s, -0.5);
}

TEST(AsStart, TheCarMayMoveAtZeroAndNotBefore) {
  for (const auto& o : kOptions) {
    const AsStartTimes s = as_start_times(o);
    EXPECT_TRUE(may_move_at(o, s, 0.0)) << o.ready_min_s << " / " << o.driving_hold_s;
    if (o.driving_hold_s > 0.0) {
      EXPECT_FALSE(may_move_at(o, s, -1e-3)) << o.ready_min_s << " / " << o.driving_hold_s;
    }
  }
}

/// The state machine stepped at every tick of a loop from the first tick of `k` to t = 0
/// (at zero_ns), Go from its tick on: may the car move at end_ns?
bool may_move_on_ticks(const mission::AsStateMachineOptions& o, const AsStartTicks& k, std::int64_t period_ns,
                       std::int64_t zero_ns, std::int64_t end_ns) {
  mission::AsStateMachine m(o);
  mission::AsInputs in;
  in.asms_on = in.ebs_armed = in.mission_selected = true;
  bool may_move = false;
  for (std::int64_t t = zero_ns - k.ready_before_ns; t <= end_ns; t += period_ns) {
    in.t_s = static_cast<double>(t) * 1e-9;
    in.go = t >= zero_ns - k.go_before_ns;
    may_move = m.step(in).may_move;
  }
  return may_move;
}

TEST(AsStart, TicksAreWholePeriodsThatKeepTheWaits) {
  const std::int64_t p = 10'000'000;
  const AsStartTicks rules = as_start_ticks(as_options(5.0, 3.0), p, 10'000'000'000);
  EXPECT_EQ(rules.ready_before_ns, 8'000'000'000);
  EXPECT_EQ(rules.go_before_ns, 3'000'000'000);
  // 15.5 ms hold -> 20 ms; 4 ms in Ready -> 10 ms more.
  const AsStartTicks odd = as_start_ticks(as_options(0.004, 0.0155), p, 10'000'000'000);
  EXPECT_EQ(odd.go_before_ns, 20'000'000);
  EXPECT_EQ(odd.ready_before_ns, 30'000'000);
  // The state machine on those ticks, its clock in seconds: the waits kept, moving at the tick of t = 0.
  for (const std::int64_t zero : {std::int64_t{0}, std::int64_t{10'000'000'000}, std::int64_t{123'450'000'000}})
    for (const auto& o : kOptions) {
      const AsStartTicks k = as_start_ticks(o, p, zero);
      EXPECT_GE(k.go_before_ns, static_cast<std::int64_t>(o.driving_hold_s * 1e9));
      EXPECT_GE(k.ready_before_ns - k.go_before_ns, static_cast<std::int64_t>(o.ready_min_s * 1e9));
      EXPECT_TRUE(may_move_on_ticks(o, k, p, zero, zero)) << o.ready_min_s << " / " << o.driving_hold_s << " at " << zero;
    }
}

mission::AutonomousSystemOptions stack_options(double ready_min_s, double driving_hold_s) {
  mission::AutonomousSystemOptions o;
  o.as = as_options(ready_min_s, driving_hold_s);
  return o;
}

TEST(AsStart, TheStackDriverStartsWithTheStacksOwnTimes) {
  // 6 s in Ready and a 4 s hold: a sequence with the rules' times (Go 5 s after Ready,
  // 3 s before 0) would leave the car waiting at t = 0.
  for (const auto& [ready, hold] : {std::pair{6.0, 4.0}, std::pair{5.0, 3.0}, std::pair{1.0, 0.25}}) {
    auto d = StackDriver::create(stack_options(ready, hold), sim::SensorSuiteOptions{});
    ASSERT_TRUE(d) << d.error().message();
    (void)d->step(sim::DriverInput{});
    EXPECT_EQ(d->last().as.state, mission::AsState::driving) << ready << " / " << hold;
    EXPECT_TRUE(d->last().as.may_move) << ready << " / " << hold;
  }
}

TEST(AsStart, TheRecordingDriverStartsWithTheStacksOwnTimes) {
  const auto dbc = car::default_dbc_path();
  ASSERT_TRUE(dbc) << dbc.error().message();
  for (const auto& [ready, hold] : {std::pair{6.0, 4.0}, std::pair{5.0, 3.0}}) {
    auto d = RecordingStackDriver::create(stack_options(ready, hold), sim::SensorSuiteOptions{}, 100.0,
                                          dbc->string(), {}, car::RecordMeta{});
    ASSERT_TRUE(d) << d.error().message();
    EXPECT_EQ(d->meta().first_tick_ns,
              RecordingStackDriver::kTimeOffsetNs - static_cast<std::int64_t>((ready + hold) * 1e9));
    (void)d->step(sim::DriverInput{});
    EXPECT_EQ(d->loop().last().as.state, mission::AsState::driving) << ready << " / " << hold;
    EXPECT_TRUE(d->loop().last().as.may_move) << ready << " / " << hold;
  }
  // A sequence longer than the log's 10 s before the start is refused, naming the options.
  auto d = RecordingStackDriver::create(stack_options(8.0, 4.0), sim::SensorSuiteOptions{}, 100.0, dbc->string(), {},
                                        car::RecordMeta{});
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message().find("ready_min_s + driving_hold_s"), std::string::npos) << d.error().message();
}

}  // namespace
}  // namespace fsd::closed_loop
