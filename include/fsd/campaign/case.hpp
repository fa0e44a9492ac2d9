// SPDX-License-Identifier: MIT
#pragma once
// The cases of a campaign: the cross product layouts x missions x profiles x sweep values
// x sensor seeds, in that order (seeds innermost), each one fsd-sim run.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fsd/campaign/campaign_spec.hpp"
#include "fsd/core/status.hpp"

namespace fsd::campaign {

struct Case {
  std::size_t index = 0;                    ///< position in the campaign (--only I..J)
  std::string id;                           ///< its folder under DIR/cases, unique in the campaign
  Layout layout;
  std::string mission;
  std::int64_t seed = 1;                    ///< sensor seed (fsd-sim --seed)
  std::optional<std::int64_t> seed_offset;  ///< relative seeds: the offset from the layout's seed
  std::optional<Profile> profile;
  std::vector<Setting> sweep_values;        ///< this case's value of each sweep key, in sweep order
  std::vector<Setting> sim;                 ///< fsd-sim flags: sim: and the swept ones
  std::vector<Setting> config;              ///< config.* sweep values: set in the profile (key without "config.")
};

/// Every case of `spec`; an error when two cases would share an id or a layout does not
/// suit a mission (a handbook layout in trackdrive, say).
Expected<std::vector<Case>> expand_cases(const CampaignSpec& spec);

/// The seed-grid column of a case: "+100" for relative seeds, "101" for absolute ones.
std::string seed_column(const Case& c);

}  // namespace fsd::campaign
