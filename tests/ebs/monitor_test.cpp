// SPDX-License-Identifier: MIT
#include "fsd/ebs/monitor.hpp"

#include <gtest/gtest.h>

#include <utility>

#include <cmath>

#include "alloc_counter.hpp"
#include "fsd/ebs/scenario.hpp"

namespace fsd::ebs {
namespace {

constexpr double kDt = 0.00025, kPeriod = 0.001;

// Named locals instead of `*create(...)` on the temporary: GCC 12 at -O3 reports a false
// -Wdangling-pointer for the latter.
EbsCircuit make_plant() {
  auto c = EbsCircuit::create({}, {}, ManualValve::closed_for_autonomous, 11);
  return std::move(*c);
}
DrivingMonitor make_monitor() {
  auto m = DrivingMonitor::create({});
  return std::move(*m);
}

struct Drive {
  EbsCircuit plant = make_plant();
  DrivingMonitor mon = make_monitor();
  double t = 0;
  ValveCommands cmd = ValveCommands::all(true);
  Drive() {
    for (int i = 0; i < 4000; ++i) plant.step(cmd, kDt);  // pressurised, EBS held off
    t = 1.0;
    mon.start(t);
  }
  MonitorOutput tick() {
    for (int i = 0; i < 4; ++i) plant.step(cmd, kDt);
    t += kPeriod;
    const MonitorOutput m = mon.step(t, plant.read_sensors(true));
    cmd = m.valves;
    return m;
  }
};

TEST(EbsMonitor, QuietWhileNominal) {
  Drive d;
  for (int i = 0; i < 20000; ++i) ASSERT_FALSE(d.tick().triggered) << "false alarm at " << d.t;
}

// A failure while driving: the monitor must open the EBS valves quickly enough that the
// brakes bite within the 200 ms reaction budget measured from the failure itself.
TEST(EbsMonitor, SensorFailureWhileDrivingBrakesWithin200ms) {
  Drive d;
  for (int i = 0; i < 500; ++i) ASSERT_FALSE(d.tick().triggered);
  const double t0 = d.t;
  ASSERT_TRUE(d.plant.set_faults(*parse_fault_set("rear.line_sensor:output_disconnected")).ok());
  MonitorOutput m;
  while (!(m = d.tick()).triggered) ASSERT_LT(d.t, t0 + 1.0);
  EXPECT_EQ(m.reason, FailureReason::sensor_out_of_range);
  EXPECT_EQ(m.circuit, CircuitId::rear);
  EXPECT_LE(m.trigger_time_s - t0, kPeriod + 1e-9);  // no debounce on a dead signal
  const StopResult s = simulate_stop(d.plant, BrakingRequirement{}, kDt);
  EXPECT_LE(m.trigger_time_s - t0 + s.reaction_s, 0.2);
  EXPECT_GE(s.mean_decel_mps2, 10.0);
}

TEST(EbsMonitor, LeakWhileDrivingTriggersBeforeBrakingIsLost) {
  Drive d;
  for (int i = 0; i < 200; ++i) ASSERT_FALSE(d.tick().triggered);
  ASSERT_TRUE(d.plant.set_faults(*parse_fault_set("front.supply_line:large_leakage")).ok());
  double violated_at = -1;  // ground truth: line pressure below the monitor's threshold
  MonitorOutput m;
  while (!(m = d.tick()).triggered) {
    ASSERT_LT(d.t, 5.0);
    if (violated_at < 0 && d.plant.state(CircuitId::front).supply_bar < MonitorOptions{}.line_min_bar)
      violated_at = d.t;
  }
  ASSERT_GT(violated_at, 0);
  EXPECT_EQ(m.circuit, CircuitId::front);
  // Debounce plus sensor noise: within debounce_s + a few periods of the truth crossing.
  EXPECT_LE(m.trigger_time_s - violated_at, MonitorOptions{}.debounce_s + 0.01);
  // The healthy rear circuit alone cannot meet 10 m/s^2 (rules: one more failure
  // must not lose braking), but braking must start within the reaction budget.
  const StopResult s = simulate_stop(d.plant, BrakingRequirement{}, kDt);
  EXPECT_LT(s.reaction_s, 0.2);
}

TEST(EbsMonitor, LateSamplesTriggerAndTriggerLatches) {
  Drive d;
  d.tick();
  const MonitorOutput m = d.mon.step(d.t + 0.05, d.plant.read_sensors(true));
  EXPECT_TRUE(m.triggered);
  EXPECT_EQ(m.reason, FailureReason::samples_late);
  EXPECT_FALSE(m.valves.energised[0] || m.valves.energised[1]);
  EXPECT_TRUE(d.tick().triggered);  // latched even with good data
  Drive e;
  EXPECT_EQ(e.mon.trigger(e.t).reason, FailureReason::external_trigger);
}

TEST(EbsMonitor, RejectsBadTimeWithoutStateChange) {
  Drive d;
  d.tick();
  EXPECT_TRUE(d.mon.step(d.t - 0.5, d.plant.read_sensors(true)).rejected);
  EXPECT_TRUE(d.mon.step(std::nan(""), d.plant.read_sensors(true)).rejected);
  EXPECT_FALSE(d.mon.last().triggered);
  EXPECT_FALSE(d.tick().triggered);
  MonitorOptions o;
  o.debounce_s = 0.5;  // would blow the 200 ms budget
  auto bad = DrivingMonitor::create(o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message().find("debounce_s"), std::string::npos);
}

TEST(EbsMonitor, StepDoesNotAllocate) {
  Drive d;
  fsd::testing::AllocationCounter counter;
  for (int i = 0; i < 5000; ++i) d.tick();
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace fsd::ebs
