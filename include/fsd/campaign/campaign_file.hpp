// SPDX-License-Identifier: MIT
#pragma once
// Reading a campaign file (YAML). Every error names the file, the line and the key, and
// comes before any case runs: unknown keys, missing or unreadable layouts and profiles,
// values fsd-sim would refuse.
#include <filesystem>
#include <string_view>

#include "fsd/campaign/campaign_spec.hpp"
#include "fsd/core/status.hpp"

namespace fsd::campaign {

/// Reads and validates the campaign file at `path`; relative paths inside it are taken
/// relative to its folder.
Expected<CampaignSpec> load_campaign(const std::filesystem::path& path);

/// The same on content in memory; `path` names it in errors and anchors relative paths.
Expected<CampaignSpec> parse_campaign(std::string_view content, const std::filesystem::path& path);

}  // namespace fsd::campaign
