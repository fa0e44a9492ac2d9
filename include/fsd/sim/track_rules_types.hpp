// SPDX-License-Identifier: MIT
#pragma once
// The track rules checker's vocabulary: the rules, a violation, the options
// (limits and measurement parameters; defaults = FS rules) and the report.
// The checker itself: fsd/sim/track_rules.hpp.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/boundary_order.hpp"
#include "fsd/core/geometry_checks.hpp"

namespace fsd::sim {

/// Which rule a violation breaks.
enum class TrackRule : unsigned char {
  invalid_value = 0,       ///< NaN/Inf cone coordinate
  missing_boundary,        ///< fewer than `min_boundary_cones` blue or yellow cones
  closed_loop,             ///< not flagged closed, or a boundary does not close
  self_intersection,       ///< a boundary crosses itself
  boundaries_cross,        ///< left and right boundaries cross each other
  lane_width,              ///< lane narrower than the minimum
  cone_gap,                ///< consecutive boundary cones too far apart
  straight_length,         ///< straight longer than the maximum
  constant_turn_diameter,  ///< constant turn wider than the maximum diameter
  hairpin_diameter,        ///< turn tighter than the minimum outside diameter
  slalom_spacing,          ///< slalom cones not in line or spaced outside the range
  lap_length,              ///< lap length outside the range
};
inline constexpr std::size_t kTrackRuleCount = 12;

constexpr std::string_view to_string(TrackRule r) noexcept {
  switch (r) {
    case TrackRule::invalid_value: return "invalid_value";
    case TrackRule::missing_boundary: return "missing_boundary";
    case TrackRule::closed_loop: return "closed_loop";
    case TrackRule::self_intersection: return "self_intersection";
    case TrackRule::boundaries_cross: return "boundaries_cross";
    case TrackRule::lane_width: return "lane_width";
    case TrackRule::cone_gap: return "cone_gap";
    case TrackRule::straight_length: return "straight_length";
    case TrackRule::constant_turn_diameter: return "constant_turn_diameter";
    case TrackRule::hairpin_diameter: return "hairpin_diameter";
    case TrackRule::slalom_spacing: return "slalom_spacing";
    case TrackRule::lap_length: return "lap_length";
  }
  return "invalid";
}

struct TrackViolation {
  TrackRule rule = TrackRule::invalid_value;
  std::string message;  ///< "<rule>: <what> <measured> <op> <limit> at (x, y)"
  double measured = 0.0;
  double limit = 0.0;
  Eigen::Vector2d location = Eigen::Vector2d::Zero();
};

/// Limits and measurement parameters; defaults are the FS track rules.
struct TrackRulesOptions {
  double min_lane_width_m = 3.0;    ///< rules: lane >= 3 m
  /// Cone placement tolerance on the lane width: a lane is accepted down to
  /// min_lane_width_m - this (EUFS comp_2021's hairpin tips measure 2.93 m).
  double lane_width_tolerance_m = 0.1;
  /// Rules: cones "about every 5 m"; +10 % for surveyed layouts (FSG19 has 5.31 m).
  double max_cone_gap_m = 5.5;
  double orange_bridge_distance_m = 1.0;  ///< orange cone this close to a gap splits it
  double max_straight_m = 80.0;           ///< rules: straights <= 80 m
  double straight_min_radius_m = 100.0;   ///< boundary radius above this counts as straight
  double max_constant_turn_diameter_m = 50.0;  ///< rules: constant turns <= 50 m diameter
  /// A turn counts as "constant" (and is checked) when it sweeps at least this.
  double constant_turn_min_sweep_rad = std::numbers::pi / 2.0;
  double min_hairpin_outside_diameter_m = 9.0;  ///< rules: hairpins >= 9 m outside diameter
  double min_slalom_spacing_m = 7.5;            ///< rules: slalom cones 7.5-12 m apart
  double max_slalom_spacing_m = 12.0;
  double slalom_line_tolerance_m = 0.5;  ///< slalom cones within this of their fitted line
  double min_lap_length_m = 200.0;       ///< rules: lap length typically 200-500 m
  double max_lap_length_m = 500.0;
  double curvature_window_m = 3.0;       ///< arc distance to the cones of the curvature circle
  double straight_curvature_window_m = 8.0;  ///< same, for finding straights (averages noise)
  double lane_width_window_fraction = 0.2;  ///< opposite boundary searched within +-this of the lap
  /// An opposite boundary farther than this is not measured as the lane width
  /// (no lane is that wide; the search stays local).
  double lane_width_search_m = 50.0;
  int min_boundary_cones = 3;               ///< fewer blue or yellow cones = missing boundary
  std::size_t max_violations_per_rule = 20;  ///< further ones are counted, not listed
  /// Coordinates outside its extent are invalid_value; same-class cones within its
  /// duplicate distance are merged (with a note).
  GeometryLimits geometry{};
  BoundaryOrderOptions boundary_order{};  ///< how lists out of driving order are reordered

  bool valid(std::string* why) const {
    auto fail = [&](const char* msg) {
      if (why) *why = msg;
      return false;
    };
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(min_lane_width_m)) return fail("min_lane_width_m must be finite and > 0");
    if (!(std::isfinite(lane_width_tolerance_m) && lane_width_tolerance_m >= 0.0 &&
          lane_width_tolerance_m < min_lane_width_m))
      return fail("lane_width_tolerance_m must be finite, >= 0 and < min_lane_width_m");
    if (!pos(max_cone_gap_m)) return fail("max_cone_gap_m must be finite and > 0");
    if (!(std::isfinite(orange_bridge_distance_m) && orange_bridge_distance_m >= 0.0))
      return fail("orange_bridge_distance_m must be finite and >= 0");
    if (!pos(max_straight_m)) return fail("max_straight_m must be finite and > 0");
    if (!pos(straight_min_radius_m)) return fail("straight_min_radius_m must be finite and > 0");
    if (!pos(max_constant_turn_diameter_m))
      return fail("max_constant_turn_diameter_m must be finite and > 0");
    if (!(std::isfinite(constant_turn_min_sweep_rad) && constant_turn_min_sweep_rad > 0.0 &&
          constant_turn_min_sweep_rad <= 2.0 * std::numbers::pi))
      return fail("constant_turn_min_sweep_rad must be in (0, 2 pi]");
    if (!pos(min_hairpin_outside_diameter_m))
      return fail("min_hairpin_outside_diameter_m must be finite and > 0");
    if (!(min_hairpin_outside_diameter_m <= max_constant_turn_diameter_m))
      return fail("min_hairpin_outside_diameter_m must be <= max_constant_turn_diameter_m");
    if (!pos(min_slalom_spacing_m) || !pos(max_slalom_spacing_m) ||
        !(min_slalom_spacing_m <= max_slalom_spacing_m))
      return fail("slalom spacing needs 0 < min_slalom_spacing_m <= max_slalom_spacing_m");
    if (!(std::isfinite(slalom_line_tolerance_m) && slalom_line_tolerance_m >= 0.0))
      return fail("slalom_line_tolerance_m must be finite and >= 0");
    if (!pos(min_lap_length_m) || !pos(max_lap_length_m) ||
        !(min_lap_length_m <= max_lap_length_m))
      return fail("lap length needs 0 < min_lap_length_m <= max_lap_length_m");
    if (!pos(curvature_window_m)) return fail("curvature_window_m must be finite and > 0");
    if (!pos(straight_curvature_window_m))
      return fail("straight_curvature_window_m must be finite and > 0");
    if (!(std::isfinite(lane_width_window_fraction) && lane_width_window_fraction > 0.0 &&
          lane_width_window_fraction <= 0.5))
      return fail("lane_width_window_fraction must be in (0, 0.5]");
    if (!pos(lane_width_search_m) || !(lane_width_search_m >= min_lane_width_m))
      return fail("lane_width_search_m must be finite and >= min_lane_width_m");
    if (min_boundary_cones < 2) return fail("min_boundary_cones must be >= 2");
    if (max_violations_per_rule < 1) return fail("max_violations_per_rule must be >= 1");
    std::string sub;
    if (!geometry.valid(&sub)) return fail(("geometry: " + sub).c_str());
    if (!boundary_order.valid(&sub)) return fail(("boundary_order: " + sub).c_str());
    return true;
  }
};

/// The checker's verdict plus what it measured (NaN when not measurable).
struct TrackRulesReport {
  std::vector<TrackViolation> violations;
  /// What the checker did that is not a violation, e.g. "left (blue) boundary
  /// list out of order (reordered)", "3 duplicate cones merged".
  std::vector<std::string> notes;
  std::array<std::size_t, kTrackRuleCount> counts{};  ///< per rule, including unlisted ones
  double lap_length_m = std::numeric_limits<double>::quiet_NaN();
  double min_lane_width_m = std::numeric_limits<double>::quiet_NaN();
  double max_cone_gap_m = std::numeric_limits<double>::quiet_NaN();
  double longest_straight_m = std::numeric_limits<double>::quiet_NaN();
  double min_outside_diameter_m = std::numeric_limits<double>::quiet_NaN();

  bool ok() const noexcept { return violations.empty(); }
  std::size_t count(TrackRule r) const noexcept { return counts[static_cast<std::size_t>(r)]; }
  bool has(TrackRule r) const noexcept { return count(r) > 0; }
  /// One line per violation (for apps and test failure messages), then one per note.
  std::string summary() const {
    std::string s = ok() ? "all track rules met" : "";
    for (const auto& v : violations) {
      if (!s.empty()) s += '\n';
      s += v.message;
    }
    for (const auto& n : notes) s += "\nnote: " + n;
    return s;
  }
};

}  // namespace fsd::sim
