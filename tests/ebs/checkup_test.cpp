// SPDX-License-Identifier: MIT
#include "fsd/ebs/checkup.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "fsd/ebs/scenario.hpp"

namespace fsd::ebs {
namespace {

FaultSet faults(const char* s) {
  auto f = parse_fault_set(s);
  EXPECT_TRUE(f) << s;
  return *f;
}

ScenarioResult run(const char* f, StartMode m, ScenarioOptions o = {}) {
  o.drive_s = 2.0;
  auto r = run_scenario(o, faults(f), m);
  EXPECT_TRUE(r) << (r ? "" : r.error().to_string());
  return *r;
}

TEST(EbsCheckup, NominalStartsPass) {
  const ScenarioResult a = run("nominal", StartMode::autonomous);
  EXPECT_EQ(a.outcome, Outcome::undetected_safe);
  EXPECT_EQ(a.failed_step, CheckupStep::passed);
  EXPECT_TRUE(a.stop_at_ready.meets(BrakingRequirement{}));
  EXPECT_LT(a.stop_at_ready.reaction_s, 0.2);
  EXPECT_GT(a.stop_at_ready.mean_decel_mps2, 10.0);
  // Sequence length: pressurise hold + leak test + 3 brake tests, a few seconds.
  EXPECT_GT(a.checkup_end_s, 3.0);
  EXPECT_LT(a.checkup_end_s, 5.0);
  const ScenarioResult m = run("nominal", StartMode::manual);
  EXPECT_EQ(m.outcome, Outcome::undetected_safe);
  EXPECT_NEAR(m.checkup_end_s, 0.5, 0.01);  // pressure-free for vent_hold_s
}

struct Expect {
  const char* fault;
  CheckupStep step;
  FailureReason reason;
};

// Where each fault shows up follows from the physics: e.g. a stuck-nominal line sensor
// looks healthy until the cylinder fill should make it dip.
TEST(EbsCheckup, SingleFaultsAreFoundInTheExpectedStep) {
  const Expect cases[] = {
      {"front.tank_line:large_leakage", CheckupStep::pressurise, FailureReason::tank_pressure_low},
      {"rear.tank_line:small_leakage", CheckupStep::leak_test, FailureReason::leak_detected},
      {"front.supply_line:small_leakage", CheckupStep::leak_test, FailureReason::leak_detected},
      {"front.supply_line:blocked", CheckupStep::pressurise, FailureReason::line_pressure_low},
      {"rear.regulator:too_high", CheckupStep::pressurise, FailureReason::line_pressure_high},
      {"rear.regulator:too_low", CheckupStep::pressurise, FailureReason::line_pressure_low},
      // 30x regulator resistance: the line needs ~0.8 s to reach 5.6 bar, plus the hold.
      {"front.regulator:low_flow_rate", CheckupStep::pressurise, FailureReason::line_pressure_low},
      {"rear.supply_line:partially_blocked", CheckupStep::rear_only, FailureReason::brake_too_slow},
      {"front.electric_valve:always_open", CheckupStep::pressurise, FailureReason::brake_not_released},
      {"rear.electric_valve:always_closed", CheckupStep::rear_only, FailureReason::brake_too_slow},
      {"front.electric_valve:no_reset_to_open", CheckupStep::front_only, FailureReason::brake_too_slow},
      {"front.line_sensor:constant_nominal", CheckupStep::front_only, FailureReason::no_line_pressure_dip},
      {"rear.line_sensor:output_disconnected", CheckupStep::pressurise, FailureReason::sensor_out_of_range},
      {"front.brake_sensor:constant_nominal", CheckupStep::pressurise, FailureReason::brake_not_released},
      {"rear.cylinder:wrong_transfer_function", CheckupStep::rear_only, FailureReason::brake_too_slow},
      {"front.cylinder:hydraulic_leakage", CheckupStep::front_only, FailureReason::brake_too_slow},
  };
  for (const Expect& e : cases) {
    const ScenarioResult r = run(e.fault, StartMode::autonomous);
    EXPECT_EQ(r.outcome, Outcome::detected_checkup) << e.fault;
    EXPECT_EQ(r.failed_step, e.step) << e.fault << " failed in " << to_string(r.failed_step);
    EXPECT_EQ(r.reason, e.reason) << e.fault << " reason " << to_string(r.reason);
  }
  const ScenarioResult r = run("rear.regulator:too_low", StartMode::autonomous);
  EXPECT_EQ(r.circuit, CircuitId::rear);
  const ScenarioResult m = run("front.manual_valve:wrong_position", StartMode::manual);
  EXPECT_EQ(m.outcome, Outcome::detected_checkup);
  EXPECT_EQ(m.failed_step, CheckupStep::vent_check);
  EXPECT_EQ(m.reason, FailureReason::not_pressure_free);
}

// The paper: the tank must be supervised by at least two pressure sensors to guarantee
// it is pressure-free for manual mode. A tank left charged (manual valve in the wrong
// position) plus one masking fault passes a one-sensor check, and the EBS then brakes
// while the driver drives. With the tank-side sensor every such pair is caught.
TEST(EbsCheckup, ManualModeNeedsTwoSensorsPerTank) {
  ScenarioOptions one_sensor;
  one_sensor.plant.tank_sensor_fitted = false;
  const ScenarioResult bad =
      run("front.manual_valve:wrong_position+front.line_sensor:constant_low", StartMode::manual,
          one_sensor);
  EXPECT_EQ(bad.outcome, Outcome::undetected_unsafe);
  EXPECT_GT(bad.manual_max_ebs_bar, 50.0);
  const ScenarioResult good =
      run("front.manual_valve:wrong_position+front.line_sensor:constant_low", StartMode::manual);
  EXPECT_EQ(good.outcome, Outcome::detected_checkup);
  EXPECT_EQ(good.reason, FailureReason::not_pressure_free);

  // Every double fault with a charged tank in manual mode.
  for (bool fitted : {false, true}) {
    ScenarioOptions o;
    o.plant.tank_sensor_fitted = fitted;
    int unsafe = 0;
    for (const Fault& f : all_single_faults(fitted)) {
      FaultSet s;
      s.add({f.circuit, Part::manual_valve, FaultMode::wrong_position});
      if (!s.add(f)) continue;
      auto r = run_scenario(o, s, StartMode::manual);
      ASSERT_TRUE(r);
      if (r->outcome == Outcome::undetected_unsafe) ++unsafe;
    }
    if (fitted) EXPECT_EQ(unsafe, 0);
    else EXPECT_GT(unsafe, 0);  // e.g. stuck-low line sensor
  }
}

TEST(EbsCheckup, RejectsBadTimeAndFailsOnBadSignals) {
  auto seq = CheckupSequence::create({}, StartMode::autonomous);
  ASSERT_TRUE(seq);
  const SensorSpec line{10.0, 0.05, 6.0}, tank{16.0, 0.08, 10.0}, brake{160.0, 0.8, 66.0};
  SensorVoltages v{};
  for (auto& c : v) c = {tank.to_volts(9.5), line.to_volts(6.0), brake.to_volts(0.0)};
  EXPECT_FALSE(seq->step(0.0, v).rejected);
  EXPECT_FALSE(seq->step(0.1, v).rejected);
  const CheckupOutput before = seq->last();
  EXPECT_TRUE(seq->step(0.05, v).rejected);  // out of order
  EXPECT_TRUE(seq->step(std::nan(""), v).rejected);
  EXPECT_EQ(seq->last().step, before.step);
  EXPECT_FALSE(seq->step(0.11, v).done());
  v[1].brake_V = std::nan("");
  const CheckupOutput out = seq->step(0.12, v);
  EXPECT_EQ(out.step, CheckupStep::failed);
  EXPECT_EQ(out.reason, FailureReason::sensor_out_of_range);
  EXPECT_EQ(out.circuit, CircuitId::rear);
  EXPECT_EQ(out.valves.energised[0], false);  // safe state: EBS applied
}

TEST(EbsCheckup, PressuriseTimesOut) {
  auto seq = CheckupSequence::create({}, StartMode::autonomous);
  ASSERT_TRUE(seq);
  const SensorSpec line{10.0, 0.05, 6.0}, tank{16.0, 0.08, 10.0}, brake{160.0, 0.8, 66.0};
  SensorVoltages v{};
  for (auto& c : v) c = {tank.to_volts(9.5), line.to_volts(3.0), brake.to_volts(0.0)};
  double t = 0;
  CheckupOutput out;
  for (int i = 0; i < 5000 && !out.done(); ++i, t += 0.001) out = seq->step(t, v);
  EXPECT_EQ(out.step, CheckupStep::failed);
  EXPECT_EQ(out.failed_in, CheckupStep::pressurise);
  EXPECT_EQ(out.reason, FailureReason::line_pressure_low);
  EXPECT_NEAR(t, CheckupOptions{}.pressurise_timeout_s, 0.0025);
}

TEST(EbsCheckup, RejectsImpossibleOptions) {
  CheckupOptions o;
  o.line_min_bar = 7.0;  // above line_max_bar
  auto s = CheckupSequence::create(o, StartMode::autonomous);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("line_min_bar"), std::string::npos);
  o = {};
  o.hold_s = 0.1;  // shorter than the build timeout
  EXPECT_FALSE(CheckupSequence::create(o, StartMode::autonomous));
  EXPECT_FALSE(CheckupSequence::create({}, static_cast<StartMode>(5)));
  EXPECT_EQ(to_string(static_cast<CheckupStep>(77)), "unknown_step");
  EXPECT_EQ(to_string(static_cast<FailureReason>(77)), "unknown_reason");
}

TEST(EbsCheckup, StepDoesNotAllocate) {
  auto plant = EbsCircuit::create({}, {}, ManualValve::closed_for_autonomous, 3);
  auto seq = CheckupSequence::create({}, StartMode::autonomous);
  ASSERT_TRUE(plant && seq);
  fsd::testing::AllocationCounter counter;
  CheckupOutput out;
  double t = 0;
  for (int k = 0; k < 20000 && !out.done(); ++k) {
    out = seq->step(t, plant->read_sensors(true));
    for (int i = 0; i < 4; ++i) plant->step(out.valves, 0.00025);
    t += 0.001;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(out.passed());
}

}  // namespace
}  // namespace fsd::ebs
