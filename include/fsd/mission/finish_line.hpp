// SPDX-License-Identifier: MIT
#pragma once
// Where the timekeeping line is. On a real track the car is staged at rest behind the
// start/finish line, and the line is marked by big orange cones (two on each side, just
// before and after it); in recent event layouts it lies 6-10 m ahead of the staging pose.
// The stack sees those cones from the start: the line runs through their centroid,
// perpendicular to the start heading (the car is staged along the lane). Only big orange
// cones in a box around the start count (ahead of the car, beside the lane), so others
// further along the lap (a second timing line) do not move it. Without any, the line is a
// configured distance ahead of the start pose.
#include <cmath>
#include <optional>
#include <span>
#include <string>

#include "fsd/core/cone.hpp"
#include "fsd/core/option_check.hpp"
#include "fsd/core/pose2.hpp"

namespace fsd::mission {

struct FinishLineOptions {
  double fallback_offset_m = 0.0;  ///< without big orange cones: the line this far ahead of the start pose [m]
  double search_ahead_m = 15.0;    ///< big orange cones up to this far ahead of the start pose mark the line [m]
  double search_behind_m = 2.0;    ///< and up to this far behind it [m]
  double search_lateral_m = 6.0;   ///< and up to this far beside it [m]

  bool valid(std::string* why) const {
    return OptionCheck(why, "finish_line.")
        .non_negative("fallback_offset_m", fallback_offset_m)
        .positive("search_ahead_m", search_ahead_m)
        .non_negative("search_behind_m", search_behind_m)
        .positive("search_lateral_m", search_lateral_m)
        .ok();
  }
};

/// The line `fallback_offset_m` ahead of the start pose.
inline Pose2d fallback_finish_line(const Pose2d& start, const FinishLineOptions& o) noexcept {
  return Pose2d{start.x + o.fallback_offset_m * std::cos(start.yaw), start.y + o.fallback_offset_m * std::sin(start.yaw),
                start.yaw};
}

/// The line marked by the big orange cones of `map` around the start; nullopt without any.
inline std::optional<Pose2d> finish_line_from_cones(std::span<const Coned> map, const Pose2d& start,
                                                    const FinishLineOptions& o) noexcept {
  const double c = std::cos(start.yaw), s = std::sin(start.yaw);
  double ahead_sum = 0.0;
  int n = 0;
  for (const Coned& cone : map) {
    if (cone.color != ConeColor::orange_big) continue;
    const double dx = cone.position.x() - start.x, dy = cone.position.y() - start.y;
    const double ahead = c * dx + s * dy, lateral = -s * dx + c * dy;
    if (ahead < -o.search_behind_m || ahead > o.search_ahead_m || std::abs(lateral) > o.search_lateral_m) continue;
    ahead_sum += ahead;
    ++n;
  }
  if (n == 0) return std::nullopt;
  const double ahead = ahead_sum / n;
  return Pose2d{start.x + ahead * c, start.y + ahead * s, start.yaw};
}

}  // namespace fsd::mission
