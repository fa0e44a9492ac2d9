// SPDX-License-Identifier: MIT
#pragma once
// The EBS check-up sequence, run before every start:
//  * manual mode: the EBS tanks must be pressure-free (valves unpowered, as when
//    driving manually);
//  * autonomous mode: every part ready and pressurised, a leak test, then each circuit
//    builds brake pressure on its own (the other one must stay released), then both;
//    each with a timeout.
// Stepped by the ECU with raw sensor voltages; step() is noexcept and allocation-free.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "fsd/core/status.hpp"
#include "fsd/ebs/pneumatic_circuit.hpp"

namespace fsd::ebs {

enum class StartMode : std::uint8_t { manual = 0, autonomous = 1 };
std::string_view to_string(StartMode m) noexcept;

/// Steps of the sequence (the step a failure was found in is reported).
enum class CheckupStep : std::uint8_t {
  vent_check = 0,  ///< manual: tanks pressure-free
  pressurise,      ///< autonomous: tank and line pressure in band, brakes released
  leak_test,       ///< autonomous: no pressure drop while holding
  front_only,      ///< autonomous: front circuit brakes alone
  rear_only,       ///< autonomous: rear circuit brakes alone
  both,            ///< autonomous: both circuits together (and re-open after a release)
  passed,
  failed,
};
inline constexpr int kNumCheckupSteps = 8;
std::string_view to_string(CheckupStep s) noexcept;

/// Why a check (or the driving monitor) failed.
enum class FailureReason : std::uint8_t {
  none = 0,
  sensor_out_of_range,   ///< open circuit, short or NaN on a sensor
  not_pressure_free,     ///< manual: pressure remains in the EBS
  tank_pressure_low,
  tank_pressure_high,
  line_pressure_low,
  line_pressure_high,
  sensors_inconsistent,  ///< regulated line pressure above the tank pressure
  brake_not_released,    ///< brake pressure where none was commanded
  leak_detected,         ///< pressure falls while holding
  brake_too_slow,        ///< brake pressure not reached within the build timeout
  other_circuit_braked,  ///< the circuit under test is not independent
  brake_pressure_lost,   ///< pressure fell below the threshold while holding
  no_line_pressure_dip,  ///< line sensor did not see the cylinder filling (stuck sensor)
  line_not_recovered,    ///< regulator did not refill the line in time
  release_too_slow,
  samples_late,          ///< monitor: no sensor sample within max_sample_gap_s
  external_trigger,      ///< monitor: emergency stop requested from outside
};
inline constexpr int kNumFailureReasons = 18;
std::string_view to_string(FailureReason r) noexcept;

/// Thresholds and timings. Defaults fit the default EbsParams (6 bar regulator,
/// ~66 bar brake pressure, 50 bar needed for 10 m/s^2).
struct CheckupOptions {
  SensorSpec tank_sensor{16.0, 0.08, 10.0};
  SensorSpec line_sensor{10.0, 0.05, 6.0};
  SensorSpec brake_sensor{160.0, 0.8, 66.0};
  bool tank_sensor_fitted = true;   ///< use the second (tank-side) pneumatic sensor
  double period_s = 0.001;          ///< expected step period (for validation only)
  double debounce_s = 0.02;         ///< a continuous condition must fail this long
  // manual
  double pressure_free_bar = 0.3;   ///< "no pressure" in manual mode
  double vent_hold_s = 0.5;         ///< pressure-free this long ...
  double vent_timeout_s = 2.0;      ///< ... within this time
  // autonomous: pressures
  double tank_min_bar = 8.0;
  double tank_max_bar = 11.0;
  double line_min_bar = 5.6;
  double line_max_bar = 6.4;
  double line_over_tank_tol_bar = 0.5;  ///< line may not read more than tank + this
  double brake_released_max_bar = 5.0;
  double brake_applied_min_bar = 55.0;  ///< each circuit must reach this (10 m/s^2 + margin)
  double pressurise_hold_s = 0.3;
  double pressurise_timeout_s = 1.0;
  double leak_test_s = 2.0;
  double max_drop_rate_barps = 0.05;    ///< fitted slope over the leak test
  // autonomous: brake tests
  double build_timeout_s = 0.15;        ///< valve command -> brake_applied_min_bar
  double hold_s = 0.3;                  ///< front_only / rear_only hold
  double both_hold_s = 0.6;
  double min_line_dip_bar = 0.8;        ///< line must dip when the cylinder fills
  double recover_margin_s = 0.05;       ///< line back in band at least this long before hold end
  double release_timeout_s = 0.3;
  bool valid(std::string* why = nullptr) const;
};

/// Decoded sensor values [bar] of one circuit; NaN = invalid signal.
struct CircuitPressures {
  double tank_bar = 0, line_bar = 0, brake_bar = 0;
};
/// Decodes raw voltages; a fitted sensor with an invalid voltage decodes to NaN.
std::array<CircuitPressures, kNumCircuits> decode(const SensorVoltages& v,
                                                  const SensorSpec& tank,
                                                  const SensorSpec& line,
                                                  const SensorSpec& brake,
                                                  bool tank_fitted) noexcept;

struct CheckupOutput {
  ValveCommands valves{};          ///< apply these until the next step
  CheckupStep step = CheckupStep::vent_check;
  FailureReason reason = FailureReason::none;  ///< set when step == failed
  CircuitId circuit = CircuitId::front;        ///< the circuit the failure was seen on
  CheckupStep failed_in = CheckupStep::vent_check;
  bool rejected = false;  ///< the input was refused (bad time); state unchanged
  bool done() const noexcept { return step == CheckupStep::passed || step == CheckupStep::failed; }
  bool passed() const noexcept { return step == CheckupStep::passed; }
};

class CheckupSequence {
 public:
  static Expected<CheckupSequence> create(const CheckupOptions& options, StartMode mode);

  /// Restarts the sequence at time t_s.
  void reset(double t_s) noexcept;
  /// One control period. Non-finite or decreasing t_s is rejected (output.rejected,
  /// state unchanged); invalid sensor voltages fail the check-up.
  CheckupOutput step(double t_s, const SensorVoltages& v) noexcept;
  const CheckupOutput& last() const noexcept { return out_; }
  StartMode mode() const noexcept { return mode_; }
  const CheckupOptions& options() const noexcept { return o_; }

 private:
  enum class Phase : std::uint8_t { apply, hold, release };
  void enter(CheckupStep s, double t) noexcept;
  void fail(FailureReason r, CircuitId c) noexcept;
  bool persistent(bool violated, double t, std::size_t slot) noexcept;
  bool steady_conditions(double t, const std::array<CircuitPressures, kNumCircuits>& p,
                         bool check_brake_released, FailureReason* r, CircuitId* c) noexcept;
  using Pressures = std::array<CircuitPressures, kNumCircuits>;
  using Circuits = std::array<bool, kNumCircuits>;
  void step_vent_check(double t, const Pressures& p) noexcept;
  void step_pressurise(double t, const Pressures& p) noexcept;
  void step_leak_test(double t, const Pressures& p) noexcept;
  // Brake tests (front_only, rear_only, both): apply until every tested circuit reaches
  // brake pressure, hold, then release; the watch and build checks return false on failure.
  void step_brake_test(double t, const Pressures& p) noexcept;
  void step_brake_release(double t, const Pressures& p) noexcept;
  bool watch_brake_test_circuits(double t, const Pressures& p, const Circuits& tested) noexcept;
  bool check_brake_build(double t, const Circuits& tested) noexcept;
  void end_brake_hold(double t, const Circuits& tested) noexcept;

  CheckupOptions o_{};
  StartMode mode_ = StartMode::autonomous;
  CheckupOutput out_{};
  double t_last_ = 0;
  bool started_ = false;
  double t_step_ = 0;    // when the current step started
  double t_phase_ = 0;   // when the current phase started
  Phase phase_ = Phase::apply;
  double ok_since_ = -1;  // pressurise / vent hold
  std::array<double, 8> violated_since_{};  // debounce slots
  FailureReason last_reason_ = FailureReason::none;
  CircuitId last_circuit_ = CircuitId::front;
  // brake test bookkeeping per circuit
  std::array<double, kNumCircuits> line_start_{}, line_min_{}, in_band_since_{};
  std::array<bool, kNumCircuits> reached_{};
  bool baseline_set_ = false;
  // leak test: least-squares slope sums per circuit and sensor (tank, line)
  struct Slope {
    double n = 0, st = 0, sp = 0, stt = 0, stp = 0;
    void add(double t, double p) noexcept { n += 1; st += t; sp += p; stt += t * t; stp += t * p; }
    double slope() const noexcept {
      const double den = n * stt - st * st;
      return den > 0 ? (n * stp - st * sp) / den : 0.0;
    }
  };
  std::array<std::array<Slope, 2>, kNumCircuits> slope_{};
};

}  // namespace fsd::ebs
