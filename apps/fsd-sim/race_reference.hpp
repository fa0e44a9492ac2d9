// SPDX-License-Identifier: MIT
#pragma once
// fsd-sim's minimum-time reference (issue 39): the lane's minimum-curvature and
// minimum-time lines of the true track for the run's car, computed once per run of a
// closed-loop lap mission (trackdrive, autocross). Every lap is compared with the
// minimum-time lap (`min_time_ratio`); `bound_s` / `ratio` stay the centerline's QSS time.
#include <optional>

#include "fsd/models/vehicle_params.hpp"
#include "fsd/planning/reference_lines.hpp"
#include "fsd/sim/scenario.hpp"

namespace fsd::app {

struct RaceReference {
  bool applies = false;                           ///< trackdrive or autocross
  std::optional<planning::ReferenceLines> lines;  ///< empty when not applicable or the computation failed
};

/// The reference of `sc` for `car`. A failure (an odd track) prints a warning on stderr
/// and leaves `lines` empty; it never stops the run.
RaceReference race_reference(const sim::Scenario& sc, const VehicleParams& car);

}  // namespace fsd::app
