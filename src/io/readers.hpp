#pragma once
// Per-format readers. Each throws detail::ParseError on malformed input.
#include <optional>
#include <string_view>

#include "fsd/core/track.hpp"

namespace fsd::io::detail {

Track read_pacsim_yaml(std::string_view content);
Track read_fssim_yaml(std::string_view content);
Track read_eufs_csv(std::string_view content);
Track read_epfl_csv(std::string_view cones, std::optional<std::string_view> centerline);
Track read_fsd_csv(std::string_view content);

/// First line of fsd's canonical format.
inline constexpr std::string_view kFsdCsvMagic = "fsd_track,1";

/// Formats without a closed/open flag: a lap is closed when both boundaries end
/// near where they start (gap below 2.5x their median cone spacing).
bool looks_closed(const Track& track);

}  // namespace fsd::io::detail
