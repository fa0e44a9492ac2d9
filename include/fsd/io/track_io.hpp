#pragma once
// Reading and writing track files. Every error message starts with
// "<file>:<line>: " (line omitted when the format has none) and says what was wrong.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/io/track_format.hpp"

namespace fsd::io {

/// Reads any supported track file. For an EPFL `<name>_cones.csv` the sibling
/// `<name>_center_line.csv`, when present, becomes the track's centerline.
Expected<Track> read_track(const std::filesystem::path& path);

/// Parses file content already in memory. `source` names it in error messages.
/// `epfl_centerline` is the content of an EPFL centerline CSV, if any, and
/// `centerline_source` names it in error messages.
Expected<Track> parse_track(std::string_view content, std::string_view source,
                            std::optional<std::string_view> epfl_centerline = std::nullopt,
                            std::string_view centerline_source = "centerline");

/// Writes fsd's canonical format; reading it back gives an identical Track.
std::string format_track(const Track& track);
Status write_track(const Track& track, const std::filesystem::path& path);

/// Names of the tracks compiled into the library ("FSG19" is the default).
const std::vector<std::string>& builtin_track_names();
/// A compiled-in track (so apps work without data files).
Expected<Track> builtin_track(std::string_view name = "FSG19");

}  // namespace fsd::io
