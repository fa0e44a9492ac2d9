// SPDX-License-Identifier: MIT
#pragma once
// The track file formats fsd reads, and content-based format detection.
#include <optional>
#include <string>
#include <string_view>

namespace fsd::io {

enum class TrackFormat {
  fsd_csv,     ///< fsd's canonical format (see docs/track-format.md); the only one written
  pacsim_yaml, ///< PacSim: `track:` root with left/right/unknown/time_keeping lists
  fssim_yaml,  ///< AMZ fssim: cones_left/cones_right/cones_orange/cones_orange_big
  eufs_csv,    ///< EUFS: tag,x,y,direction,x_variance,y_variance,xy_covariance
  epfl_csv,    ///< EPFL track_database cones: cone_type,X,Y,Z,std_X,std_Y,std_Z,right,left
};

constexpr std::string_view to_string(TrackFormat f) noexcept {
  switch (f) {
    case TrackFormat::fsd_csv: return "fsd_csv";
    case TrackFormat::pacsim_yaml: return "pacsim_yaml";
    case TrackFormat::fssim_yaml: return "fssim_yaml";
    case TrackFormat::eufs_csv: return "eufs_csv";
    case TrackFormat::epfl_csv: return "epfl_csv";
  }
  return "invalid";
}

/// Detects the format from the content, not the file name, as leniently as the
/// readers read: a UTF-8 byte order mark, comment lines before the header (or a
/// commented header), columns in any order with spaces after the commas, YAML
/// keys anywhere in the file (quoted or not). nullopt when nothing matches.
std::optional<TrackFormat> detect_track_format(std::string_view content);

/// Why detect_track_format found nothing: what it looked for and the first line
/// it found (non-printable bytes escaped), e.g. for an error message.
std::string describe_unknown_format(std::string_view content);

}  // namespace fsd::io
