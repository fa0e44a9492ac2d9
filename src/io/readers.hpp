// SPDX-License-Identifier: MIT
#pragma once
// Per-format readers. Each throws detail::ParseError on malformed input and on
// geometry outside the limits (finite, extent, cone_count of
// fsd/core/geometry_checks.hpp), with the line.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fsd/core/boundary_order.hpp"
#include "fsd/core/geometry_checks.hpp"
#include "fsd/core/track.hpp"
#include "parse_error.hpp"

namespace fsd::io::detail {

/// A track as read, with where each cone came from and what the reader assumed.
struct ReadTrack {
  Track track;
  std::array<std::vector<std::size_t>, kConeColorCount> cone_lines{};  ///< line of every cone
  bool has_start = false;         ///< the file gave a start pose
  bool has_closed_flag = false;   ///< the file said whether the lap is closed
  bool has_name = false;          ///< the file named the track (possibly with an empty name)
  std::vector<std::pair<std::size_t, std::string>> warnings;  ///< (line or 0, text)

  /// Adds a cone read on `line`; throws when it is one cone too many.
  void add(Coned cone, std::size_t line, const GeometryLimits& limits) {
    if (auto m = cone_count_violation(track.cone_count() + 1, limits); !m.empty()) throw ParseError(line, m);
    cone_lines[static_cast<std::size_t>(cone.color)].push_back(line);
    track.add(std::move(cone));
  }
};

ReadTrack read_pacsim_yaml(std::string_view content, const GeometryLimits& limits);
ReadTrack read_fssim_yaml(std::string_view content, const GeometryLimits& limits);
ReadTrack read_eufs_csv(std::string_view content, const GeometryLimits& limits);
ReadTrack read_epfl_csv(std::string_view cones, std::optional<std::string_view> centerline,
                        const GeometryLimits& limits);
ReadTrack read_fsd_csv(std::string_view content, const GeometryLimits& limits);

/// First line of fsd's canonical format.
inline constexpr std::string_view kFsdCsvMagic = "fsd_track,1";

/// Formats without a closed/open flag: a lap is closed when both boundaries,
/// cones listed twice left out and in driving order (`lists`, from
/// fsd/core/boundary_order.hpp), end near where they start (gap below 2.5x
/// their median cone spacing).
bool looks_closed(const Track& track, const BoundaryLists& lists);

/// Column names of a CSV header line (a comment's text for a commented header).
std::vector<std::string_view> csv_header(std::string_view line);

}  // namespace fsd::io::detail
