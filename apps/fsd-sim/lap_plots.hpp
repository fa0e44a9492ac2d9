// SPDX-License-Identifier: MIT
#pragma once
// fsd-sim report's lap traces (issue 38 item 7): speed, steering angle and lateral
// acceleration against the distance along the centerline from the timing line, one colour
// per lap so that the laps overlay, with the minimum-time line's QSS profile beside them;
// with simulated sensors also the cones per detector frame.
#include <opencv2/core.hpp>

#include "race_reference.hpp"
#include "fsd/sim/runner.hpp"
#include "fsd/sim/scenario.hpp"

namespace fsd::app {

/// The plots stacked, `width` pixels wide. They run along the distance of a timed lap of
/// a closed path, so a run without one gives an empty image.
cv::Mat lap_plots(const sim::Scenario& sc, const sim::RunResult& r, const RaceReference& ref, int width);

}  // namespace fsd::app
