// SPDX-License-Identifier: MIT
#pragma once
// Simulation of the EBS pneumatics and hydraulics as an equivalent electric circuit
// (paper, section "Emergency Brake System"): pressure [bar] is the voltage, flow
// [bar*L/s] the current, volumes [L] are capacitors, connections and orifices are
// resistors [bar per bar*L/s = s/L]; the pressure regulator and the air cylinder with
// its brake master cylinder are two-ports. Integrated with forward Euler.
//
// One circuit (front and rear are identical and independent):
//
//   tank T --R_tank_line-- I --[regulator]-- O --R_supply_line-- S --[electric valve]--
//     |                    |                 |                    |        |exhaust
//   manual vent valve   tank sensor       (relief)            line sensor   |
//                                                                           R_cyl_line
//                                   brake <- shuttle valve <- H <-[cylinder]- C
//                                              ^ pedal
//
// Electric valve: 3/2 normally open. De-energised (power loss) it connects S to the
// cylinder (EBS brakes); energised it closes S and vents the cylinder.
#include <array>
#include <cstdint>
#include <string>

#include "fsd/core/status.hpp"
#include "fsd/ebs/fault.hpp"

namespace fsd::ebs {

/// Sensor characteristic: ratiometric 0.5-4.5 V over 0..full scale; a disconnected
/// output reads 0 V (pull-down), which the decoder flags as out of range.
struct SensorSpec {
  double full_scale_bar = 10.0;  ///< pressure at 4.5 V
  double noise_bar = 0.05;       ///< standard deviation of the output noise
  double nominal_bar = 6.0;      ///< reading of a healthy sensor when the EBS is ready
  double zero_V = 0.5;           ///< output at 0 bar
  double span_V = 4.0;           ///< output change from 0 bar to full scale
  double valid_min_V = 0.4;      ///< below: open circuit / short to ground
  double valid_max_V = 4.6;      ///< above: short to supply
  double to_volts(double p_bar) const noexcept;
  /// Pressure for a voltage; NaN when the voltage is outside the valid band or NaN.
  double to_bar(double volts) const noexcept;
  bool valid(std::string* why = nullptr) const;
};

/// How much each failure mode changes its component (documented, configurable).
struct FaultMagnitudes {
  double large_leak_R = 0.5;            ///< leak to atmosphere [s/L]
  double small_leak_R = 100.0;          ///< leak to atmosphere [s/L] (~0.1 bar/s on the tank)
  double partially_blocked_factor = 10.0;  ///< resistance multiplier
  double blocked_factor = 1e6;          ///< resistance multiplier (no flow)
  double regulator_too_high_factor = 1.25;  ///< set-point multiplier
  double regulator_too_low_factor = 0.7;    ///< set-point multiplier
  double regulator_low_flow_factor = 30.0;  ///< regulator resistance multiplier
  double hydraulic_leak_ratio = 1.5;   ///< leak / supply conductance: H settles at 1/(1+ratio)
  double wrong_transfer_factor = 0.5;  ///< hydraulic gain multiplier
  bool valid(std::string* why = nullptr) const;
};

/// Physical parameters of one circuit. Defaults: 1 L tank at 10 bar, 6 bar regulator,
/// cylinder filled with a ~25 ms time constant.
struct CircuitParams {
  double tank_volume_L = 1.0;
  double inlet_volume_L = 0.03;     ///< regulator inlet and tank sensor port
  double outlet_volume_L = 0.03;    ///< regulator outlet
  double supply_volume_L = 0.03;    ///< supply line and electric valve inlet
  double cylinder_volume_L = 0.04;  ///< air cylinder (dead volume plus stroke)
  double tank_line_R = 0.25;
  double supply_line_R = 0.2;
  double cylinder_line_R = 0.2;
  double valve_R = 0.05;            ///< electric valve, supply -> cylinder port
  double exhaust_R = 0.3;           ///< electric valve, cylinder -> exhaust port
  double vent_R = 2.0;              ///< manual valve in vent position (tank to atmosphere)
  double regulator_R = 0.15;        ///< regulator flow resistance
  double regulator_relief_R = 1.0;  ///< relieving regulator: outlet to atmosphere
  double regulator_set_bar = 6.0;
  double fill_pressure_bar = 10.0;  ///< tank pressure after filling
  double cylinder_preload_bar = 0.5;      ///< return spring: pressure before the piston moves
  double hydraulic_gain = 12.0;           ///< bar hydraulic per bar pneumatic above preload
  double hydraulic_time_constant_s = 0.01;
  double decel_per_bar_mps2 = 0.12;       ///< vehicle deceleration per bar of brake pressure
  bool valid(std::string* why = nullptr) const;
};

/// The whole EBS: two circuits, their sensors, fault magnitudes and the grip limit.
struct EbsParams {
  std::array<CircuitParams, kNumCircuits> circuit = [] {
    std::array<CircuitParams, kNumCircuits> c{};
    c[1].decel_per_bar_mps2 = 0.08;  // rear axle brakes less
    return c;
  }();
  SensorSpec tank_sensor{16.0, 0.08, 10.0};
  SensorSpec line_sensor{10.0, 0.05, 6.0};
  SensorSpec brake_sensor{160.0, 0.8, 66.0};
  bool tank_sensor_fitted = true;  ///< two pneumatic sensors per tank (paper) or only one
  FaultMagnitudes faults{};
  double grip_limit_mps2 = 15.0;   ///< deceleration the tyres can transmit
  bool valid(std::string* why = nullptr) const;
};

/// Operating position of the manual valve (set by the team before a start).
enum class ManualValve : std::uint8_t { closed_for_autonomous = 0, vent_for_manual = 1 };

/// Pressures of one circuit [bar] and the valve spool position.
struct CircuitState {
  double tank_bar = 0, inlet_bar = 0, outlet_bar = 0, supply_bar = 0, cylinder_bar = 0;
  double hydraulic_bar = 0;  ///< EBS master cylinder (before the shuttle valve)
  bool valve_open = true;    ///< spool passes supply -> cylinder (spring position)
};

/// Raw sensor outputs [V] of one circuit.
struct CircuitVoltages {
  double tank_V = 0, line_V = 0, brake_V = 0;
};
using SensorVoltages = std::array<CircuitVoltages, kNumCircuits>;

/// Electric valve commands. energised = true holds the EBS off.
struct ValveCommands {
  std::array<bool, kNumCircuits> energised{false, false};
  static constexpr ValveCommands all(bool e) noexcept { return {{e, e}}; }
};

/// The simulated plant. Copyable (a snapshot can be run forward on its own).
class EbsCircuit {
 public:
  /// Validates params and faults. `manual_valve` is the position the team chose; a
  /// manual_valve:wrong_position fault flips it. The tank starts at fill pressure
  /// unless it was vented for manual mode; everything downstream starts at 0 bar.
  static Expected<EbsCircuit> create(const EbsParams& params, const FaultSet& faults,
                                     ManualValve manual_valve, std::uint64_t noise_seed = 1);

  /// Largest stable and accurate Euler step for these parameters (0.2 x the
  /// smallest RC time constant of the network, faults included).
  double max_step_s() const noexcept { return max_step_s_; }

  /// Advances by dt [s] (0 < dt <= max_step_s(), else nothing happens and false).
  /// pedal_bar: driver pedal master cylinder pressure per circuit.
  bool step(const ValveCommands& cmd, double dt_s,
            const std::array<double, kNumCircuits>& pedal_bar = {0.0, 0.0}) noexcept;

  /// Sensor outputs including faults and (when enabled) noise; advances the noise RNG.
  SensorVoltages read_sensors(bool with_noise = true) noexcept;

  /// Changes the active faults at run time (e.g. a failure while driving).
  Status set_faults(const FaultSet& faults);

  const CircuitState& state(CircuitId c) const noexcept { return x_[idx(c)]; }
  CircuitState& mutable_state(CircuitId c) noexcept { return x_[idx(c)]; }
  /// Hydraulic pressure at the brakes: shuttle valve = max(EBS, pedal).
  double brake_bar(CircuitId c) const noexcept;
  /// Vehicle deceleration from the true brake pressures, limited by grip.
  double deceleration_mps2() const noexcept;
  /// Stored air in the circuit, sum of V*p [bar*L] (for conservation checks).
  double air_content_barL(CircuitId c) const noexcept;
  ManualValve manual_valve_actual(CircuitId c) const noexcept { return mv_actual_[idx(c)]; }
  const EbsParams& params() const noexcept { return p_; }
  const FaultSet& faults() const noexcept { return faults_; }

 private:
  struct Derived {  // per-circuit effective values with faults applied
    double R_tank_line, R_supply_line, R_cyl_line;
    double g_leak_inlet, g_leak_supply, g_leak_cyl;
    double reg_set, R_reg;
    double hyd_gain, hyd_leak_ratio;
    FaultMode valve_mode;
    std::array<FaultMode, 3> sensor_mode;  // tank, line, brake
  };
  static constexpr std::size_t idx(CircuitId c) noexcept { return static_cast<std::size_t>(c); }
  void derive() noexcept;
  double noise() noexcept;
  double sensor_out(const SensorSpec& s, FaultMode m, double truth, bool with_noise) noexcept;

  EbsParams p_{};
  FaultSet faults_{};
  std::array<CircuitState, kNumCircuits> x_{};
  std::array<Derived, kNumCircuits> d_{};
  std::array<ManualValve, kNumCircuits> mv_actual_{};
  std::array<double, kNumCircuits> pedal_{0.0, 0.0};
  double max_step_s_ = 0;
  std::uint64_t rng_ = 1;
};

}  // namespace fsd::ebs
