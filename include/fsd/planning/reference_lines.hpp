// SPDX-License-Identifier: MIT
#pragma once
// The reference lines of a closed track: the lane from its cones (race_lane.hpp), the
// minimum-curvature line and the minimum-time line in it, with their QSS lap times for one
// car. The minimum-time lap is the bound a run's laps are judged by (fsd-sim's
// `min_time_lap_s`); the minimum-curvature lap is the usual first racing line. No I/O.
//
// The boundaries may be listed in any order: each cone is placed at the arc length of its
// nearest point on the centerline and every boundary is joined in that order, which is
// the driving order the lane needs.
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/planning/min_curvature_line.hpp"
#include "fsd/planning/min_time_line.hpp"
#include "fsd/planning/race_lane.hpp"

namespace fsd::planning {

struct ReferenceLineOptions {
  RaceLaneOptions lane{};
  MinTimeOptions min_time{};  ///< its `start` options make the minimum-curvature line
};

struct ReferenceLines {
  RaceLane lane;
  RaceLine min_curvature;  ///< profile.lap_s: its flying QSS lap [s]
  RaceLine min_time;       ///< profile.lap_s: the minimum-time flying lap [s], <= min_curvature's
};

namespace detail {

/// Arc length along the closed or open polyline `line` of the point nearest to `q`.
inline double arc_length_of_nearest(const std::vector<Eigen::Vector2d>& line, bool closed, const Eigen::Vector2d& q) {
  const std::size_t n = line.size(), segs = closed ? n : n - 1;
  double best = std::numeric_limits<double>::infinity(), best_s = 0.0, s = 0.0;
  for (std::size_t i = 0; i < segs; ++i) {
    const Eigen::Vector2d a = line[i], ab = line[(i + 1) % n] - a;
    const double len = ab.norm();
    const double t = len > 0.0 ? std::clamp((q - a).dot(ab) / (len * len), 0.0, 1.0) : 0.0;
    const double d = (a + t * ab - q).squaredNorm();
    if (d < best) best = d, best_s = s + t * len;
    s += len;
  }
  return best_s;
}

/// `cones` sorted by the arc length of their nearest centerline point (ties keep their order).
inline std::vector<Eigen::Vector2d> in_driving_order(std::vector<Eigen::Vector2d> cones,
                                                     const std::vector<Eigen::Vector2d>& centerline, bool closed) {
  std::vector<double> s(cones.size());
  for (std::size_t i = 0; i < cones.size(); ++i) s[i] = arc_length_of_nearest(centerline, closed, cones[i]);
  std::vector<std::size_t> order(cones.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s[a] < s[b]; });
  std::vector<Eigen::Vector2d> out;
  out.reserve(cones.size());
  for (std::size_t i : order) out.push_back(cones[i]);
  return out;
}

}  // namespace detail

/// The lane and both racing lines of the closed track with `centerline` (>= 3 points, the
/// closing point not repeated) between the cones `left` (blue) and `right` (yellow), for
/// `car`. Errors come from the lane or an optimiser and name the step.
inline Expected<ReferenceLines> reference_lines(const std::vector<Eigen::Vector2d>& centerline,
                                                const std::vector<Eigen::Vector2d>& left,
                                                const std::vector<Eigen::Vector2d>& right, const VehicleParams& car,
                                                const ReferenceLineOptions& o = {}) {
  if (centerline.size() < 3)
    return Status(StatusCode::invalid_argument, "reference lines: the centerline has fewer than 3 points");
  auto lane = make_race_lane(centerline, true, detail::in_driving_order(left, centerline, true),
                             detail::in_driving_order(right, centerline, true), car, o.lane);
  if (!lane) return lane.error();
  auto mc = min_curvature_line(*lane, car, o.min_time.start);
  if (!mc) return Status(mc.error().code(), "reference lines: " + mc.error().message());
  auto mt = min_time_line(*lane, car, o.min_time, &*mc);
  if (!mt) return Status(mt.error().code(), "reference lines: " + mt.error().message());
  return ReferenceLines{std::move(*lane), std::move(*mc), std::move(*mt)};
}

}  // namespace fsd::planning
