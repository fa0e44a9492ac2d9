// SPDX-License-Identifier: MIT
#pragma once
// One simulated start: the plant with a fault set, the check-up sequence, then (for
// autonomous starts) the driving monitor, and the ground truth: can the car brake
// with the EBS as the rules require whenever the sequence says "ready"?
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/ebs/checkup.hpp"
#include "fsd/ebs/monitor.hpp"
#include "fsd/ebs/pneumatic_circuit.hpp"

namespace fsd::ebs {

/// What the EBS must achieve (FS rules facts): react within 200 ms and decelerate
/// with >= 10 m/s^2 on average, here from the EBS-test speed of 40 km/h.
struct BrakingRequirement {
  double initial_speed_mps = 40.0 / 3.6;
  double min_mean_decel_mps2 = 10.0;  ///< mean from brake onset to standstill
  double max_reaction_s = 0.2;        ///< trigger -> deceleration >= onset_decel_mps2
  double onset_decel_mps2 = 1.0;      ///< "the brakes bite"
  double max_stop_time_s = 5.0;       ///< give up (not stopped)
  double manual_max_ebs_bar = 2.0;    ///< manual driving: EBS brake pressure above this is unsafe
  bool valid(std::string* why = nullptr) const;
};

/// Truth of one emergency stop from a plant snapshot (both valves unpowered).
struct StopResult {
  bool stopped = false;
  double reaction_s = std::numeric_limits<double>::infinity();
  double mean_decel_mps2 = 0;
  double distance_m = 0;
  double stop_time_s = 0;
  bool meets(const BrakingRequirement& r) const noexcept {
    return stopped && reaction_s <= r.max_reaction_s && mean_decel_mps2 >= r.min_mean_decel_mps2;
  }
};
/// Runs the plant copy forward with the EBS triggered at t = 0 (dt within max_step_s()).
StopResult simulate_stop(EbsCircuit plant, const BrakingRequirement& req, double dt_s) noexcept;

/// Classification of a start with faults.
enum class Outcome : std::uint8_t {
  detected_checkup = 0,  ///< the check-up refused the start
  detected_driving,      ///< the monitor triggered the safe state in time
  undetected_safe,       ///< nothing noticed, but the EBS met the requirement throughout
  undetected_unsafe,     ///< "ready", yet the EBS could not brake as required
};
inline constexpr int kNumOutcomes = 4;
std::string_view to_string(Outcome o) noexcept;
constexpr bool is_detected(Outcome o) noexcept {
  return o == Outcome::detected_checkup || o == Outcome::detected_driving;
}

struct ScenarioOptions {
  EbsParams plant{};             ///< sensor specs and tank_sensor_fitted are copied into
  CheckupOptions checkup{};      ///< checkup and monitor so that they always agree
  MonitorOptions monitor{};
  BrakingRequirement requirement{};
  double dt_s = 0.00025;         ///< physics step (must be <= plant max_step_s())
  double control_period_s = 0.001;  ///< check-up / monitor rate (integer multiple of dt_s)
  double drive_s = 30.0;         ///< simulated autonomous driving after "ready"
  double manual_drive_s = 1.0;   ///< simulated manual driving after a passed manual check
                                 ///< (valves are open throughout, pressure shows within ~0.1 s)
  bool sensor_noise = true;
  std::uint64_t seed = 1;
  double parameter_spread = 0.0;  ///< relative +-spread on volumes, resistances, set-point,
                                  ///< fill pressure and hydraulic gain (0 = exact defaults)
  double trace_period_s = 0.0;    ///< > 0: record a trace at this period
  bool valid(std::string* why = nullptr) const;
};

struct TraceSample {
  double t_s = 0;
  std::array<CircuitState, kNumCircuits> truth{};
  std::array<double, kNumCircuits> brake_bar{};
  std::array<CircuitPressures, kNumCircuits> measured{};
  ValveCommands valves{};
  CheckupStep step = CheckupStep::pressurise;
  bool monitor_triggered = false;
};

struct ScenarioResult {
  StartMode mode = StartMode::autonomous;
  Outcome outcome = Outcome::undetected_safe;
  CheckupStep failed_step = CheckupStep::passed;  ///< where the check-up failed (if it did)
  FailureReason reason = FailureReason::none;     ///< check-up or monitor reason
  CircuitId circuit = CircuitId::front;
  double checkup_end_s = 0;
  double detect_time_s = std::numeric_limits<double>::quiet_NaN();  ///< monitor trigger time
  StopResult stop_at_ready{};   ///< autonomous: EBS triggered right at "ready"
  StopResult stop_at_end{};     ///< autonomous: at the monitor trigger or end of the drive
  double manual_max_ebs_bar = 0;  ///< manual: max true EBS brake pressure while driving
  std::vector<TraceSample> trace;
};

/// Builds the (possibly spread) plant parameters for a seed, as run_scenario does.
EbsParams scenario_params(const ScenarioOptions& o);
Expected<ScenarioResult> run_scenario(const ScenarioOptions& options, const FaultSet& faults,
                                      StartMode mode);

}  // namespace fsd::ebs
