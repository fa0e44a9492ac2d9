// SPDX-License-Identifier: MIT
#pragma once
// The dynamic disciplines the simulator scores.
#include <optional>
#include <string_view>

namespace fsd::sim {

enum class Discipline { acceleration, skidpad, autocross, trackdrive };

constexpr std::string_view to_string(Discipline d) noexcept {
  switch (d) {
    case Discipline::acceleration: return "acceleration";
    case Discipline::skidpad: return "skidpad";
    case Discipline::autocross: return "autocross";
    case Discipline::trackdrive: return "trackdrive";
  }
  return "invalid";
}

constexpr std::optional<Discipline> parse_discipline(std::string_view s) noexcept {
  for (Discipline d : {Discipline::acceleration, Discipline::skidpad, Discipline::autocross,
                       Discipline::trackdrive})
    if (to_string(d) == s) return d;
  return std::nullopt;
}

}  // namespace fsd::sim
