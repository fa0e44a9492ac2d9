// SPDX-License-Identifier: MIT
#pragma once
// Reading and writing track files. Every error message starts with
// "<file>:<line>: " (line omitted when the format has none) and says what was
// wrong; geometry outside GeometryLimits (fsd/core/geometry_checks.hpp) is an
// error naming the rule. What a reader had to assume is a warning.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/geometry_checks.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/io/track_format.hpp"

namespace fsd::io {

/// A track as read, and what the reader had to assume: cones listed twice (kept
/// as listed; the simulator and the rules checker merge them), a start pose
/// derived because the file has none, a missing EPFL centerline file.
struct TrackFile {
  Track track;
  std::vector<std::string> warnings;  ///< each "<file>[:<line>]: <what>"
};

/// Reads any supported track file. For an EPFL `<name>_cones.csv` the sibling
/// `<name>_center_line.csv`, when present, becomes the track's centerline.
Expected<TrackFile> read_track_file(const std::filesystem::path& path, const GeometryLimits& limits = {});

/// Parses file content already in memory. `source` names it in messages.
/// `epfl_centerline` is the content of an EPFL centerline CSV, if any, and
/// `centerline_source` names it in messages.
Expected<TrackFile> parse_track_file(std::string_view content, std::string_view source,
                                     std::optional<std::string_view> epfl_centerline = std::nullopt,
                                     std::string_view centerline_source = "centerline",
                                     const GeometryLimits& limits = {});

/// read_track_file and parse_track_file for code that shows no warnings to a
/// person (tests, built-in tracks); apps print TrackFile::warnings.
Expected<Track> read_track(const std::filesystem::path& path);
Expected<Track> parse_track(std::string_view content, std::string_view source,
                            std::optional<std::string_view> epfl_centerline = std::nullopt,
                            std::string_view centerline_source = "centerline");

/// fsd's canonical format; reading it back gives an identical Track. A track
/// the reader would refuse is refused here with the reason (non-finite or
/// out-of-extent values, a covariance that is not one, a name with a line break).
Expected<std::string> format_track(const Track& track, const GeometryLimits& limits = {});
Status write_track(const Track& track, const std::filesystem::path& path, const GeometryLimits& limits = {});

/// Names of the tracks compiled into the library ("FSG19" is the default).
const std::vector<std::string>& builtin_track_names();
/// A compiled-in track (so apps work without data files).
Expected<Track> builtin_track(std::string_view name = "FSG19");

}  // namespace fsd::io
