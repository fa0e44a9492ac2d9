// SPDX-License-Identifier: MIT
#pragma once
// The simulator's configuration file (fsd-sim --config FILE.yaml): the vehicle, the
// simulated sensors, the cone detector and the stack's module options. Four sections:
//   vehicle:  fsd::VehicleParams, the keys of fsd-car's `vehicle` section
//   sensors:  gnss, imu, gss (fsd::sim::*SimOptions: schedule, noise, outage windows)
//   detector: the cone detector (fsd::sim::ConeDetectorSimOptions: schedule, the two
//             cameras' range, field of view, noise model and misses, colour errors,
//             false positives)
//   stack:    fsd-car's keys of the modules the simulator's stack runs (sim_stack_groups())
// It is read by fsd-car's rules and loader (fsd/car/config_schema.hpp): keys mirror the
// C++ field names, a missing key keeps the Options struct's default, an unknown key, a
// value of the wrong type, a non-finite number or a value the module's valid() refuses is
// an error "file:line:column: key.path: what".
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/car/config.hpp"
#include "fsd/car/config_schema.hpp"
#include "fsd/core/status.hpp"
#include "fsd/mission/autonomous_system_options.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/sim/runner.hpp"
#include "fsd/sim/sensor_suite.hpp"

namespace fsd::closed_loop {

/// One simulator configuration. Every default is the Options structs' own: an empty file
/// is the built-in simulator.
struct SimConfig {
  VehicleParams vehicle{};
  /// `sensors` (gnss, imu, gss) and `detector` (cones) sections.
  sim::SensorSuiteOptions sensors{};
  /// `stack`: fsd-car's configuration; only sim_stack_groups() are read and applied.
  car::FsdCarConfig stack{};
};

/// The fsd-car groups the `stack` section accepts, in file order: the ones the simulator
/// hands to the stack (fsd::mission::AutonomousSystemOptions), as fsd-car --run does. The
/// car's vehicle is the `vehicle` section; its mission comes from --mission and --laps.
const std::vector<std::string>& sim_stack_groups();

/// The key tree of `config` (bound to it: reading a field stores into `config`).
car::ConfigSchema sim_config_schema(SimConfig& config);

/// Reads a configuration from text; `name` stands for the file in messages. Errors:
/// parse_error (malformed YAML, unknown key, wrong type, non-finite number),
/// invalid_argument (a value the module refuses).
Expected<SimConfig> parse_sim_config(std::string_view yaml, std::string_view name = "<config>");
/// The same from a file (not_found when it cannot be read).
Expected<SimConfig> load_sim_config(const std::filesystem::path& path);

/// Every key with its value, as a file parse_sim_config() reads back to the same
/// configuration (fsd-sim --print-config; config/sim/default.yaml is the defaults').
std::string sim_config_yaml(const SimConfig& config);

/// A stable fingerprint of the configuration (FNV-1a of sim_config_yaml(), 16 hex digits):
/// equal for equal configurations, whatever file or comments they came from.
std::string sim_config_hash(const SimConfig& config);

/// The run's vehicle and simulated sensors.
void apply(const SimConfig& config, sim::RunOptions& run);
/// The stack's vehicle and module options (mission, laps and the rest stay as given).
void apply(const SimConfig& config, mission::AutonomousSystemOptions& stack);

}  // namespace fsd::closed_loop
