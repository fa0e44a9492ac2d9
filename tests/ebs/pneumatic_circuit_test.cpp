// SPDX-License-Identifier: MIT
#include "fsd/ebs/pneumatic_circuit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_counter.hpp"

namespace fsd::ebs {
namespace {

constexpr double kDt = 0.00025;

EbsCircuit make(const FaultSet& f = {}, ManualValve mv = ManualValve::closed_for_autonomous,
                const EbsParams& p = {}) {
  auto e = EbsCircuit::create(p, f, mv);
  EXPECT_TRUE(e) << (e ? "" : e.error().to_string());
  return std::move(*e);
}

FaultSet one(const char* name) {
  auto f = parse_fault_set(name);
  EXPECT_TRUE(f) << name;
  return *f;
}

void run(EbsCircuit& e, const ValveCommands& cmd, double seconds, double dt = kDt) {
  const long n = std::lround(seconds / dt);
  for (long i = 0; i < n; ++i) ASSERT_TRUE(e.step(cmd, dt));
}

// Steady state of the network, derived by hand: with the valve closed the regulator
// outlet and supply sit at the set-point and the tank gave (V_O + V_S) * set of air,
// shared with the inlet volume; opening the valve adds the cylinder volume.
TEST(EbsCircuit, SteadyStatesMatchClosedForm) {
  const CircuitParams cp{};
  EbsCircuit e = make();
  run(e, ValveCommands::all(true), 2.0);
  const double set = cp.regulator_set_bar, fill = cp.fill_pressure_bar;
  const double tank_closed = (fill * cp.tank_volume_L - set * (cp.outlet_volume_L + cp.supply_volume_L)) /
                             (cp.tank_volume_L + cp.inlet_volume_L);
  for (CircuitId c : {CircuitId::front, CircuitId::rear}) {
    EXPECT_NEAR(e.state(c).supply_bar, set, 1e-6);
    EXPECT_NEAR(e.state(c).outlet_bar, set, 1e-6);
    EXPECT_NEAR(e.state(c).tank_bar, tank_closed, 1e-6);
    EXPECT_NEAR(e.state(c).inlet_bar, tank_closed, 1e-6);
    EXPECT_NEAR(e.state(c).cylinder_bar, 0.0, 1e-9);
    EXPECT_NEAR(e.brake_bar(c), 0.0, 1e-9);
  }
  run(e, ValveCommands::all(false), 2.0);  // power loss: both valves open
  const double tank_open =
      (fill * cp.tank_volume_L -
       set * (cp.outlet_volume_L + cp.supply_volume_L + cp.cylinder_volume_L)) /
      (cp.tank_volume_L + cp.inlet_volume_L);
  const double h = cp.hydraulic_gain * (set - cp.cylinder_preload_bar);
  for (CircuitId c : {CircuitId::front, CircuitId::rear}) {
    EXPECT_NEAR(e.state(c).cylinder_bar, set, 1e-6);
    EXPECT_NEAR(e.state(c).tank_bar, tank_open, 1e-6);
    EXPECT_NEAR(e.state(c).hydraulic_bar, h, 1e-5);
  }
  const EbsParams p{};
  EXPECT_NEAR(e.deceleration_mps2(),
              h * (p.circuit[0].decel_per_bar_mps2 + p.circuit[1].decel_per_bar_mps2), 1e-4);
}

// With no path to atmosphere (valve open, no vent, no leak) forward Euler must
// conserve the total air V*p exactly: every flow leaves one capacitor and enters another.
TEST(EbsCircuit, ConservesAirWithoutVents) {
  EbsCircuit e = make();
  run(e, ValveCommands::all(true), 1.0);
  const double before = e.air_content_barL(CircuitId::front);
  run(e, ValveCommands::all(false), 0.5);  // cylinder fills from the tank
  EXPECT_NEAR(e.air_content_barL(CircuitId::front), before, 1e-9 * before);
  EXPECT_GT(e.state(CircuitId::front).cylinder_bar, 5.0);
}

std::vector<double> trace(double dt) {
  EbsCircuit e = make();
  std::vector<double> out;
  auto rec = [&](const ValveCommands& cmd, double seconds) {
    const long n = std::lround(seconds / dt);
    const long every = std::lround(0.001 / dt);
    for (long i = 0; i < n; ++i) {
      e.step(cmd, dt);
      if ((i + 1) % every == 0)
        for (CircuitId c : {CircuitId::front, CircuitId::rear}) {
          const CircuitState& x = e.state(c);
          for (double v : {x.tank_bar, x.inlet_bar, x.outlet_bar, x.supply_bar, x.cylinder_bar,
                           x.hydraulic_bar / 10.0})
            out.push_back(v);
        }
    }
  };
  rec(ValveCommands::all(true), 0.3);
  rec(ValveCommands{{false, true}}, 0.3);
  rec(ValveCommands::all(true), 0.2);
  rec(ValveCommands::all(false), 0.3);
  return out;
}

TEST(EbsCircuit, HalvingTheStepChangesTracesByLessThanOnePercent) {
  const auto a = trace(kDt), b = trace(kDt / 2), c = trace(kDt / 4);
  ASSERT_EQ(a.size(), b.size());
  double peak = 0, dab = 0, dbc = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    peak = std::max(peak, std::abs(b[i]));
    dab = std::max(dab, std::abs(a[i] - b[i]));
    dbc = std::max(dbc, std::abs(b[i] - c[i]));
  }
  EXPECT_LT(dab / peak, 0.01);
  // Forward Euler is first order: halving again roughly halves the change.
  EXPECT_NEAR(dab / dbc, 2.0, 0.5);
}

TEST(EbsCircuit, PressuresNeverNegativeUnderAnySingleFault) {
  for (const Fault& f : all_single_faults()) {
    for (ManualValve mv : {ManualValve::closed_for_autonomous, ManualValve::vent_for_manual}) {
      FaultSet s;
      s.add(f);
      EbsCircuit e = make(s, mv);
      double lo = 0;
      const ValveCommands seq[] = {ValveCommands::all(true), ValveCommands::all(false),
                                   ValveCommands::all(true)};
      for (const auto& cmd : seq)
        for (int i = 0; i < 2000; ++i) {
          ASSERT_TRUE(e.step(cmd, std::min(kDt, e.max_step_s())));
          for (CircuitId c : {CircuitId::front, CircuitId::rear}) {
            const CircuitState& x = e.state(c);
            for (double v : {x.tank_bar, x.inlet_bar, x.outlet_bar, x.supply_bar, x.cylinder_bar,
                             x.hydraulic_bar})
              lo = std::min(lo, v);
          }
        }
      EXPECT_GE(lo, 0.0) << to_string(f);
    }
  }
}

TEST(EbsCircuit, ShuttleValvePassesTheHigherPressure) {
  EbsCircuit e = make();
  run(e, ValveCommands::all(true), 0.5);
  ASSERT_TRUE(e.step(ValveCommands::all(true), kDt, {80.0, 10.0}));
  EXPECT_DOUBLE_EQ(e.brake_bar(CircuitId::front), 80.0);
  EXPECT_DOUBLE_EQ(e.brake_bar(CircuitId::rear), 10.0);
  run(e, ValveCommands::all(false), 0.5);
  ASSERT_TRUE(e.step(ValveCommands::all(false), kDt, {10.0, std::nan("")}));
  EXPECT_NEAR(e.brake_bar(CircuitId::front), 66.0, 0.1);  // EBS wins
  EXPECT_NEAR(e.brake_bar(CircuitId::rear), 66.0, 0.1);   // NaN pedal ignored
}

TEST(EbsCircuit, FaultsActAsSpecified) {
  const EbsParams p{};
  const double set = p.circuit[0].regulator_set_bar;
  {
    EbsCircuit e = make(one("front.regulator:too_high"));
    run(e, ValveCommands::all(true), 2.0);
    EXPECT_NEAR(e.state(CircuitId::front).supply_bar, 1.25 * set, 1e-3);
    EXPECT_NEAR(e.state(CircuitId::rear).supply_bar, set, 1e-3);  // circuits independent
  }
  {
    EbsCircuit e = make(one("rear.regulator:too_low"));
    run(e, ValveCommands::all(true), 2.0);
    EXPECT_NEAR(e.state(CircuitId::rear).supply_bar, 0.7 * set, 1e-3);
  }
  {
    EbsCircuit e = make(one("front.regulator:no_regulation"));
    run(e, ValveCommands::all(true), 3.0);
    EXPECT_NEAR(e.state(CircuitId::front).supply_bar, e.state(CircuitId::front).tank_bar, 1e-3);
  }
  {
    EbsCircuit e = make(one("front.supply_line:blocked"));
    run(e, ValveCommands::all(true), 1.0);
    EXPECT_LT(e.state(CircuitId::front).supply_bar, 0.01);
  }
  {
    EbsCircuit e = make(one("front.cylinder:hydraulic_leakage+rear.cylinder:wrong_transfer_function"));
    run(e, ValveCommands::all(false), 2.0);
    const double h = 12.0 * (set - 0.5);
    EXPECT_NEAR(e.state(CircuitId::front).hydraulic_bar, h / 2.5, 1e-3);
    EXPECT_NEAR(e.state(CircuitId::rear).hydraulic_bar, h * 0.5, 1e-3);
  }
  {
    EbsCircuit e = make(one("front.electric_valve:no_reset_to_open"));
    run(e, ValveCommands::all(true), 0.5);
    run(e, ValveCommands::all(false), 0.5);
    EXPECT_FALSE(e.state(CircuitId::front).valve_open);
    EXPECT_LT(e.brake_bar(CircuitId::front), 1e-6);
    EXPECT_GT(e.brake_bar(CircuitId::rear), 60.0);
  }
  {
    // Small leak: the tank loses ~ p / (R_leak * V_tank) = 6 / 100 bar/s via the supply line.
    EbsCircuit e = make(one("front.supply_line:small_leakage"));
    run(e, ValveCommands::all(true), 1.0);
    const double t0 = e.state(CircuitId::front).tank_bar;
    run(e, ValveCommands::all(true), 2.0);
    const double rate = (t0 - e.state(CircuitId::front).tank_bar) / 2.0;
    EXPECT_NEAR(rate, set / 100.0 / (1.0 + 0.03), 0.003);
  }
  {
    EbsCircuit e = make(one("front.line_sensor:output_disconnected+front.tank_sensor:constant_high+"
                            "rear.brake_sensor:constant_nominal+rear.line_sensor:constant_low"));
    run(e, ValveCommands::all(true), 1.0);
    const SensorVoltages v = e.read_sensors(true);
    EXPECT_EQ(v[0].line_V, 0.0);
    EXPECT_DOUBLE_EQ(v[0].tank_V, 4.5);
    EXPECT_DOUBLE_EQ(p.brake_sensor.to_bar(v[1].brake_V), p.brake_sensor.nominal_bar);
    EXPECT_DOUBLE_EQ(v[1].line_V, 0.5);
    EXPECT_TRUE(std::isnan(p.line_sensor.to_bar(v[0].line_V)));
  }
}

TEST(EbsCircuit, ManualValvePositionSetsTheInitialTank) {
  EXPECT_EQ(make({}, ManualValve::vent_for_manual).state(CircuitId::front).tank_bar, 0.0);
  EXPECT_EQ(make({}, ManualValve::closed_for_autonomous).state(CircuitId::front).tank_bar, 10.0);
  // Wrong position in manual mode: the tank was never vented.
  EbsCircuit w = make(one("rear.manual_valve:wrong_position"), ManualValve::vent_for_manual);
  EXPECT_EQ(w.state(CircuitId::rear).tank_bar, 10.0);
  EXPECT_EQ(w.state(CircuitId::front).tank_bar, 0.0);
  // Wrong position in autonomous mode: the tank vents through the manual valve.
  EbsCircuit a = make(one("front.manual_valve:wrong_position"));
  run(a, ValveCommands::all(true), 10.0);  // vent time constant ~ vent_R * V_tank = 2 s
  EXPECT_LT(a.state(CircuitId::front).tank_bar, 0.5);
  EXPECT_GT(a.state(CircuitId::rear).tank_bar, 9.0);
}

TEST(EbsCircuit, SensorDecodingFlagsOpenCircuitsAndNaN) {
  const SensorSpec s{10.0, 0.0, 6.0};
  EXPECT_DOUBLE_EQ(s.to_bar(s.to_volts(6.0)), 6.0);
  EXPECT_DOUBLE_EQ(s.to_volts(50.0), 4.5);  // saturates
  EXPECT_TRUE(std::isnan(s.to_bar(0.0)));
  EXPECT_TRUE(std::isnan(s.to_bar(5.0)));
  EXPECT_TRUE(std::isnan(s.to_bar(std::nan(""))));
}

TEST(EbsCircuit, RejectsBadParametersAndSteps) {
  EbsParams p;
  p.circuit[1].tank_volume_L = std::nan("");
  auto bad = EbsCircuit::create(p, {}, ManualValve::closed_for_autonomous);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message().find("volumes"), std::string::npos);
  p = {};
  p.circuit[0].fill_pressure_bar = 5.0;
  EXPECT_FALSE(EbsCircuit::create(p, {}, ManualValve::closed_for_autonomous));
  p = {};
  p.faults.regulator_too_low_factor = 1.5;
  EXPECT_FALSE(EbsCircuit::create(p, {}, ManualValve::closed_for_autonomous));
  EXPECT_FALSE(EbsCircuit::create({}, {}, static_cast<ManualValve>(9)));
  p = {};
  p.tank_sensor_fitted = false;
  EXPECT_FALSE(EbsCircuit::create(p, one("front.tank_sensor:constant_low"),
                                  ManualValve::closed_for_autonomous));

  EbsCircuit e = make();
  const CircuitState before = e.state(CircuitId::front);
  EXPECT_FALSE(e.step(ValveCommands::all(true), 1.0));  // unstable step refused
  EXPECT_FALSE(e.step(ValveCommands::all(true), std::nan("")));
  EXPECT_FALSE(e.step(ValveCommands::all(true), -kDt));
  EXPECT_EQ(e.state(CircuitId::front).tank_bar, before.tank_bar);
  EXPECT_GT(e.max_step_s(), kDt);
  EXPECT_FALSE(e.set_faults(one("front.manual_valve:wrong_position")).ok());
}

TEST(EbsCircuit, StepAndSensorsDoNotAllocate) {
  EbsCircuit e = make(one("front.tank_line:small_leakage"));
  fsd::testing::AllocationCounter counter;
  double sink = 0;
  for (int i = 0; i < 4000; ++i) {
    e.step(ValveCommands{{i % 2000 < 1000, true}}, kDt);
    sink += e.read_sensors(true)[0].line_V;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace fsd::ebs
