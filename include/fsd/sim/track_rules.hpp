// SPDX-License-Identifier: MIT
#pragma once
// Rules checker for autocross/trackdrive layouts (FS track rules, see
// docs/sim-tracks.md): lane width, cone spacing, straights, constant turns,
// hairpins, slaloms, lap length, closed loop, no self-intersection.
//
// How each rule is formalised (every limit is an option, defaults = rules):
//  * Boundaries are the blue (left) and yellow (right) cones, same-class cones
//    listed twice merged, in driving order: a list out of order is reordered
//    along the lane (fsd/core/boundary_order.hpp) with a note "boundary list
//    out of order (reordered)", not reported as gaps and crossings. They are
//    joined by straight segments (closed loop when `Track::closed`). Both sides
//    must run in the same direction (the checker aligns their starting points).
//  * lane_width: for every cone, the distance to the *opposite boundary
//    polyline* (point-to-segment, not cone-to-nearest-cone), restricted to the
//    part of that boundary within `lane_width_window_fraction` of the lap in
//    progress, so a different section of the track running nearby is not taken
//    for the opposite side, and within `lane_width_search_m`. The minimum
//    distance between two polylines is attained at a vertex of one of them, so
//    this is the exact narrowest gap.
//  * cone_gap: distance between consecutive cones of one boundary; orange cones
//    (start line, lanes) within `orange_bridge_distance_m` of the segment split it.
//  * closed_loop: the track must be flagged closed and each boundary's closing
//    segment (last -> first cone) must be no longer than `max_cone_gap_m`.
//  * Curvature at a cone: signed Menger curvature of the circle through the
//    cone and the nearest cones at least `curvature_window_m` before and after
//    it along its boundary (exact for cones on a circular arc).
//  * straight_length: a straight is a maximal run of consecutive cones whose
//    local radius (over `straight_curvature_window_m`, which averages cone
//    placement noise) exceeds `straight_min_radius_m`, extended at both ends
//    over the cones still straight on the short window; its length is the
//    boundary arc length from its first to its last cone plus half of the gap
//    to the turning cone at each end (where the turn starts is not known
//    better than one cone gap).
//  * hairpin_diameter: outside diameter of a turn at a cone = 2 R on the outer
//    boundary, 2 (R + w) on the inner boundary (w = local lane width); the
//    minimum over all turning cones must be >= the limit.
//  * constant_turn_diameter: lane-centre diameter at a turning cone is
//    2 R + w on the inner boundary, 2 R - w on the outer one; a run of turning
//    cones of one sign that are all wider than the limit and together sweep at
//    least `constant_turn_min_sweep_rad` is a violation (value: median diameter).
//  * lap_length: mean of the two closed boundary lengths.
//  * self_intersection / boundaries_cross: proper segment intersection tests
//    between non-adjacent segments of one boundary / between the two boundaries.
//  * slalom_spacing: `fsd::Track` has no slalom-cone class, so slaloms are
//    checked by check_slalom() on an explicit list of slalom cones.
// The checker does no I/O; it is O(n log n) in the cones (k-d trees and a
// segment grid, fsd/sim/detail/segment_grid.hpp): one function per rule in
// fsd/sim/detail/track_rules_checks.hpp and track_rules_curvature.hpp.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fsd/core/boundary_order.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/detail/track_geometry.hpp"
#include "fsd/sim/detail/track_rules_boundary.hpp"
#include "fsd/sim/detail/track_rules_checks.hpp"
#include "fsd/sim/detail/track_rules_curvature.hpp"
#include "fsd/sim/track_rules_types.hpp"

namespace fsd::sim {

namespace detail {

/// Notes for what order_track changed.
inline void note_ordering(const OrderedTrack& o, TrackRulesReport& report) {
  if (o.duplicates_merged > 0)
    report.notes.push_back(std::to_string(o.duplicates_merged) + " duplicate cone" +
                           (o.duplicates_merged == 1 ? "" : "s") + " (listed twice) merged");
  if (o.left_reordered) report.notes.push_back("left (blue) boundary list out of order (reordered)");
  if (o.right_reordered) report.notes.push_back("right (yellow) boundary list out of order (reordered)");
}

/// Both sides as measured: oriented along the lane, with segment curvatures and widths.
inline Sides prepare_sides(const Track& track, const TrackRulesOptions& o) {
  Sides sides{make_boundary(track.of(ConeColor::blue), track.closed),
              make_boundary(track.of(ConeColor::yellow), track.closed)};
  orient_boundaries(sides[0], sides[1]);
  compute_segment_curvature(sides[0]);
  compute_segment_curvature(sides[1]);
  compute_width(sides[0], sides[1], o.lane_width_window_fraction, o.lane_width_search_m);
  compute_width(sides[1], sides[0], o.lane_width_window_fraction, o.lane_width_search_m);
  return sides;
}

}  // namespace detail

/// Checks a closed autocross/trackdrive layout against the track rules.
/// Returns an error only for invalid options; a bad track is a report with
/// violations (NaN or out-of-extent coordinates are an `invalid_value` violation).
inline Expected<TrackRulesReport> check_track_rules(const Track& input, const TrackRulesOptions& options = {}) {
  using namespace detail;
  std::string why;
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "TrackRulesOptions: " + why);
  TrackRulesReport report;
  ReportBuilder out(report, options.max_violations_per_rule);
  if (!check_values(input, options, out)) return report;  // nothing else is meaningful
  const OrderedTrack ordered =
      order_track(input, options.geometry.duplicate_distance_m, options.boundary_order);
  note_ordering(ordered, report);
  const Track& track = ordered.track;
  if (!check_boundaries_present(track, options, out)) return report;
  Sides sides = prepare_sides(track, options);
  check_cone_gaps(sides, track, options, out);
  check_crossings(sides, options.max_violations_per_rule, out);
  check_lane_width(sides, options, out);
  check_curvature_rules(sides, options, out);
  check_lap_length(sides, track, options, out);
  return report;
}

/// Checks a slalom: cones in a straight line (within `slalom_line_tolerance_m`
/// of their least-squares line), consecutive spacing within
/// [min_slalom_spacing_m, max_slalom_spacing_m]. Needs at least 2 cones.
inline Expected<TrackRulesReport> check_slalom(const std::vector<Eigen::Vector2d>& cones,
                                               const TrackRulesOptions& options = {}) {
  using namespace detail;
  std::string why;
  if (!options.valid(&why))
    return Status(StatusCode::invalid_argument, "TrackRulesOptions: " + why);
  if (cones.size() < 2)
    return Status(StatusCode::invalid_argument, "check_slalom: needs at least 2 cones, got " +
                                                    std::to_string(cones.size()));
  TrackRulesReport report;
  ReportBuilder out(report, options.max_violations_per_rule);
  for (const auto& c : cones)
    if (!c.allFinite()) {
      out.add_message(TrackRule::invalid_value, "slalom cone coordinate is not finite",
                      std::numeric_limits<double>::quiet_NaN(), 0.0, {0.0, 0.0});
      return report;
    }
  for (std::size_t i = 1; i < cones.size(); ++i) {
    const double d = (cones[i] - cones[i - 1]).norm();
    const P2 mid{0.5 * (cones[i].x() + cones[i - 1].x()), 0.5 * (cones[i].y() + cones[i - 1].y())};
    if (d < options.min_slalom_spacing_m)
      out.add(TrackRule::slalom_spacing, "slalom cone spacing", d, "<",
              options.min_slalom_spacing_m, mid);
    else if (d > options.max_slalom_spacing_m)
      out.add(TrackRule::slalom_spacing, "slalom cone spacing", d, ">",
              options.max_slalom_spacing_m, mid);
  }
  // Total least squares line through the cones.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& c : cones) mean += c;
  mean /= static_cast<double>(cones.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& c : cones) cov += (c - mean) * (c - mean).transpose();
  const double a = cov(0, 0), b = cov(0, 1), d = cov(1, 1);
  const double theta = 0.5 * std::atan2(2.0 * b, a - d);  // principal direction
  const Eigen::Vector2d normal(-std::sin(theta), std::cos(theta));
  for (const auto& c : cones) {
    const double off = std::abs(normal.dot(c - mean));
    if (off > options.slalom_line_tolerance_m)
      out.add(TrackRule::slalom_spacing, "slalom cone off the line by", off, ">",
              options.slalom_line_tolerance_m, {c.x(), c.y()});
  }
  return report;
}

}  // namespace fsd::sim
