// SPDX-License-Identifier: MIT
#pragma once
// A case ready to run: its fsd-sim arguments, the profile it runs with and its hash.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fsd/campaign/case.hpp"
#include "fsd/core/status.hpp"

namespace fsd::campaign {

struct PreparedCase {
  Case c;
  /// The profile text with the case's config.* values set: written to the case folder and
  /// passed as --config; empty without config.* sweeps (the profile file is passed as is).
  std::optional<std::string> derived_profile;
  std::string hash;  ///< 16 hex digits over every input of the run
};

/// Prepares every case: reads the track and profile files (their content enters the
/// hash), applies config.* values. `simulator_hash` identifies the fsd-sim binary.
Expected<std::vector<PreparedCase>> prepare_cases(const std::vector<Case>& cases, const std::string& simulator_hash);

/// The case's fsd-sim command line (without the program), writing into `out_dir`; a derived
/// profile is expected at out_dir/profile.yaml.
std::vector<std::string> fsd_sim_args(const PreparedCase& pc, const std::filesystem::path& out_dir);

/// `profile` (YAML text, may be empty) with each dotted key set to its value.
Expected<std::string> profile_with(const std::string& profile, const std::vector<Setting>& values);

}  // namespace fsd::campaign
