// SPDX-License-Identifier: MIT
#pragma once
// A campaign as read from its YAML file (docs/campaigns.md): which layouts, missions,
// sensor seeds, simulator profiles and option sweeps make its cases, and what a case must
// reach to pass. Paths are absolute; every value has been validated.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fsd/campaign/criteria.hpp"

namespace fsd::campaign {

/// Where a layout's track comes from; each maps to one fsd-sim --track argument.
enum class LayoutKind {
  file,       ///< a track file (--track FILE)
  builtin,    ///< a track compiled into fsd (--track builtin:NAME)
  generator,  ///< a generated track: a family and a layout seed
  handbook,   ///< the rules' acceleration/skidpad layout (--track handbook)
};

/// The sensor seeds of a layout's cases (fsd-sim --seed): the values themselves, or, when
/// relative, offsets added to the layout's base seed, so that a generated track and its sensor
/// noise can share one number.
struct SeedSpec {
  bool relative = true;
  std::vector<std::int64_t> values{0};
};

struct Layout {
  std::string name;                   ///< label in case ids, tables and the grid ("FSG19", "random-7")
  LayoutKind kind = LayoutKind::file;
  std::filesystem::path file;         ///< LayoutKind::file: the track file
  std::string source;                 ///< builtin: its name; generator: the family ("random")
  std::int64_t seed = 1;              ///< the base of relative sensor seeds; for a generator also its track seed
  int line = 0;                       ///< its line in the campaign file
  std::vector<std::string> missions;  ///< this layout's own missions; empty: the campaign's
  std::optional<SeedSpec> seeds;      ///< sensor seeds for this layout alone; unset: the campaign's
};

/// One fsd-sim flag and its value ("laps" -> "--laps 2").
struct Setting {
  std::string key;
  std::string value;
};

/// A swept key and its values: each value makes its own cases. Keys are fsd-sim flags
/// (as in `sim:`) or `config.<path>`, a key set in the case's simulator profile.
struct Sweep {
  std::string key;
  std::vector<std::string> values;
  int line = 0;
};

/// A simulator profile (fsd-sim --config FILE); "name" labels its cases.
struct Profile {
  std::string name;
  std::filesystem::path file;
};

struct CampaignSpec {
  std::string name;                          ///< from `name:`, default the file's stem
  std::string description;                   ///< from `description:` (shown in results.md)
  std::filesystem::path file;                ///< the campaign file
  std::vector<Layout> layouts;               ///< generator ranges expanded, one per track
  std::vector<std::string> missions{"trackdrive"};
  SeedSpec seeds;
  std::vector<Profile> profiles;             ///< empty: fsd-sim's own defaults
  std::vector<Setting> sim;                  ///< fsd-sim flags for every case
  std::vector<Sweep> sweeps;
  Criteria criteria;
};

/// The fsd-sim flags a campaign may set (sim:, sweep:), in the order they are passed.
const std::vector<std::string>& sim_setting_keys();

/// Generator families fsd-sim's --track accepts: "random" (--track random, the track
/// seed is the sensor seed) and the track families of fsd/sim/track_families.hpp
/// (--track generated:FAMILY:SEED, any sensor seed).
const std::vector<std::string>& generator_families();

/// "" when `value` is valid for fsd-sim flag `key`, else what is wrong.
std::string check_sim_setting(const std::string& key, const std::string& value);

}  // namespace fsd::campaign
