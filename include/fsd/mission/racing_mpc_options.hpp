// SPDX-License-Identifier: MIT
#pragma once
// The options of the racing MPC as the stack drives it (racing_mpc.hpp): its cold start at
// a standstill, its braking at the end of a mission, and the lane from the cones.
#include <string>

#include "fsd/core/option_check.hpp"
#include "fsd/planning/race_lane.hpp"

namespace fsd::mission {

struct RacingMpcOptions {
  double restart_after_s = 1.0;        ///< cold start after this long at a standstill without progress (0: never) [s]
  double restart_below_mps = 0.2;      ///< a standstill for the cold start [m/s]
  double stop_speed_margin_mps = 1.0;  ///< braking at the end: the speed limit this far below the measured speed [m/s]
  /// The lane row from the cones of the gate path (start() with boundaries); false: the
  /// fixed MpcOptions::lane_half_width_m around the centerline. Off by default: on the
  /// generalisation campaign it knocks more cones than the fixed half width, which keeps
  /// the car's corners further from the cones (docs/journal/control.md, "lane from the
  /// cones").
  bool lane_from_cones = false;
  /// The clearance the lane keeps: its margin_m, between the car's outline and a cone's
  /// base, must cover the localisation error, the mapped cones' error and how far the
  /// car strays from its plan between two solves.
  planning::RaceLaneOptions lane = [] {
    planning::RaceLaneOptions l;
    l.margin_m = 0.25;
    return l;
  }();

  bool valid(std::string* why) const {
    return OptionCheck(why, "racing.")
        .non_negative("restart_after_s", restart_after_s)
        .positive("restart_below_mps", restart_below_mps)
        .positive("stop_speed_margin_mps", stop_speed_margin_mps)
        .satisfies([this](std::string* w) { return lane_valid(w); })
        .ok();
  }

 private:
  /// The lane options' own check, its message naming the field as racing.lane.FIELD.
  bool lane_valid(std::string* why) const {
    if (lane.valid(why)) return true;
    const std::string own = "race lane: ";
    if (why && why->starts_with(own)) *why = "lane." + why->substr(own.size());
    return false;
  }
};

}  // namespace fsd::mission
