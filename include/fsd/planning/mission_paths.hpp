// SPDX-License-Identifier: MIT
#pragma once
// Hard-coded centerlines for Acceleration and Skidpad (paper: "As the track layout for
// Acceleration and Skidpad is well known ... the track centerline is hardcoded and is
// independent of the detected cones"), from the FS rules geometry, and a progress-based
// sequencer that knows the current phase and lap.
//
// Mission frame: Acceleration — origin at the centre of the start line, x along the
// driving direction. Skidpad — origin at the crossing point of the figure of eight, x
// along the entry direction, right circle centred at (0, -R), left at (0, +R)
// (ISO 8855: y to the left). `origin` places that frame in the map.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/angle.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/planning/centerline_spline.hpp"

namespace fsd::planning {

enum class MissionPhase : unsigned char {
  acceleration,  ///< Acceleration: start line to finish line
  braking,       ///< Acceleration: exit lane after the finish line
  entry,         ///< Skidpad: entry lane up to the crossing point
  right_lap_1,
  right_lap_2,   ///< timed
  left_lap_1,
  left_lap_2,    ///< timed
  exit,          ///< Skidpad: exit lane
  finished,      ///< beyond the end of the path
};

constexpr std::string_view to_string(MissionPhase p) noexcept {
  switch (p) {
    case MissionPhase::acceleration: return "acceleration";
    case MissionPhase::braking: return "braking";
    case MissionPhase::entry: return "entry";
    case MissionPhase::right_lap_1: return "right_lap_1";
    case MissionPhase::right_lap_2: return "right_lap_2";
    case MissionPhase::left_lap_1: return "left_lap_1";
    case MissionPhase::left_lap_2: return "left_lap_2";
    case MissionPhase::exit: return "exit";
    case MissionPhase::finished: return "finished";
  }
  return "invalid";
}

struct PhaseSpan {
  MissionPhase phase = MissionPhase::finished;
  double begin_m = 0.0;  ///< progress where the phase starts
  double end_m = 0.0;    ///< progress where it ends
};

/// A mission centerline (open spline, map frame) and where each phase lies along it.
struct MissionPath {
  CenterlineSpline spline;
  std::vector<PhaseSpan> phases;
  std::vector<Eigen::Vector2d> points;  ///< the spline's points (map frame)

  MissionPhase phase_at(double progress_m) const noexcept {
    for (const PhaseSpan& p : phases)
      if (progress_m >= p.begin_m && progress_m < p.end_m) return p.phase;
    return progress_m < 0.0 && !phases.empty() ? phases.front().phase : MissionPhase::finished;
  }
  /// Progress where a phase starts; NaN if the path has no such phase.
  double phase_begin_m(MissionPhase phase) const noexcept {
    for (const PhaseSpan& p : phases)
      if (p.phase == phase) return p.begin_m;
    return std::nan("");
  }
};

struct AccelerationOptions {
  double length_m = 75.0;          ///< start line to finish line (FS rules)
  double start_offset_m = 0.3;     ///< the car starts this far behind the start line
  double braking_length_m = 100.0; ///< exit (braking) lane after the finish line
  double spacing_m = 4.0;          ///< point spacing of the centerline
  Pose2d origin{};                 ///< start-line centre and driving direction in the map

  bool valid(std::string* why) const {
    auto bad = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (!(std::isfinite(length_m) && length_m > 0.0)) return bad("length_m must be > 0");
    if (!(std::isfinite(start_offset_m) && start_offset_m >= 0.0)) return bad("start_offset_m must be >= 0");
    if (!(std::isfinite(braking_length_m) && braking_length_m > 0.0)) return bad("braking_length_m must be > 0");
    if (!(std::isfinite(spacing_m) && spacing_m > 0.0)) return bad("spacing_m must be > 0");
    if (!(std::isfinite(origin.x) && std::isfinite(origin.y) && std::isfinite(origin.yaw)))
      return bad("origin must be finite");
    return true;
  }
};

struct SkidpadOptions {
  double circle_distance_m = 18.25;  ///< distance between the circle centres (FS rules)
  double inner_diameter_m = 15.25;   ///< inner circle diameter (FS rules)
  double outer_diameter_m = 21.25;   ///< outer circle diameter (FS rules)
  double entry_length_m = 15.0;      ///< entry lane before the crossing point
  double exit_length_m = 20.0;       ///< exit lane after the crossing point
  int laps_per_side = 2;             ///< laps of each circle (FS rules: 2)
  double spacing_m = 4.0;            ///< point spacing (adjusted to divide a lap)
  Pose2d origin{};                   ///< crossing point and entry direction in the map

  /// Radius of the lane centre: midway between inner and outer circle.
  double centerline_radius_m() const noexcept { return 0.25 * (inner_diameter_m + outer_diameter_m); }

  bool valid(std::string* why) const {
    auto bad = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (!(std::isfinite(inner_diameter_m) && inner_diameter_m > 0.0 &&
          std::isfinite(outer_diameter_m) && outer_diameter_m > inner_diameter_m))
      return bad("diameters must satisfy 0 < inner_diameter_m < outer_diameter_m");
    if (!(std::isfinite(circle_distance_m) &&
          std::abs(circle_distance_m - 2.0 * centerline_radius_m()) < 0.5))
      return bad("circle_distance_m must be about twice the centerline radius (circles touch at the crossing)");
    if (!(std::isfinite(entry_length_m) && entry_length_m > 0.0)) return bad("entry_length_m must be > 0");
    if (!(std::isfinite(exit_length_m) && exit_length_m > 0.0)) return bad("exit_length_m must be > 0");
    if (laps_per_side < 1 || laps_per_side > 10) return bad("laps_per_side must be in [1, 10]");
    if (!(std::isfinite(spacing_m) && spacing_m > 0.0 && spacing_m < centerline_radius_m()))
      return bad("spacing_m must be > 0 and below the circle radius");
    if (!(std::isfinite(origin.x) && std::isfinite(origin.y) && std::isfinite(origin.yaw)))
      return bad("origin must be finite");
    return true;
  }
};

namespace detail {
inline void add_straight(std::vector<Eigen::Vector2d>* pts, double x0, double x1, double spacing,
                         bool include_end) {
  const auto n = static_cast<int>(std::max(1.0, std::round((x1 - x0) / spacing)));
  for (int k = 0; k < n + (include_end ? 1 : 0); ++k)
    pts->push_back(Eigen::Vector2d(x0 + (x1 - x0) * k / n, 0.0));
}
inline Expected<MissionPath> finish_path(std::vector<Eigen::Vector2d> pts,
                                         const std::vector<std::pair<MissionPhase, std::size_t>>& starts,
                                         const Pose2d& origin) {
  for (auto& p : pts) p = origin.transform(p);
  auto spline = CenterlineSpline::fit(pts, false);
  if (!spline) return spline.error();
  MissionPath path;
  path.spline = std::move(*spline);
  path.points = std::move(pts);
  const auto& knots = path.spline.knots();
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const double b = knots[starts[i].second];
    const double e = i + 1 < starts.size() ? knots[starts[i + 1].second] : path.spline.length_m();
    path.phases.push_back({starts[i].first, b, e});
  }
  return path;
}
}  // namespace detail

/// Acceleration: one straight from the car's start (start_offset_m behind the line)
/// through the finish line and the braking lane.
inline Expected<MissionPath> acceleration_path(const AccelerationOptions& o = {}) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, why);
  std::vector<Eigen::Vector2d> pts;
  detail::add_straight(&pts, -o.start_offset_m, o.length_m, o.spacing_m, false);
  const std::size_t finish = pts.size();
  detail::add_straight(&pts, o.length_m, o.length_m + o.braking_length_m, o.spacing_m, true);
  return detail::finish_path(std::move(pts), {{MissionPhase::acceleration, 0}, {MissionPhase::braking, finish}},
                             o.origin);
}

/// Skidpad: entry, laps_per_side x right circle (clockwise), laps_per_side x left circle
/// (counter-clockwise), exit; all laps start and end at the crossing point.
inline Expected<MissionPath> skidpad_path(const SkidpadOptions& o = {}) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, why);
  const double R = o.centerline_radius_m();
  const auto n = static_cast<int>(std::max(8.0, std::round(2.0 * pi_v<double> * R / o.spacing_m)));
  std::vector<Eigen::Vector2d> pts;
  std::vector<std::pair<MissionPhase, std::size_t>> starts;
  starts.push_back({MissionPhase::entry, 0});
  detail::add_straight(&pts, -o.entry_length_m, 0.0, o.spacing_m, false);
  const MissionPhase right[2] = {MissionPhase::right_lap_1, MissionPhase::right_lap_2};
  const MissionPhase left[2] = {MissionPhase::left_lap_1, MissionPhase::left_lap_2};
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;  // right circle: centre at -R (clockwise)
    for (int lap = 0; lap < o.laps_per_side; ++lap) {
      // Laps beyond the second keep the phase of the second (timed) lap.
      starts.push_back({side == 0 ? right[lap > 0 ? 1 : 0] : left[lap > 0 ? 1 : 0], pts.size()});
      for (int k = 0; k < n; ++k) {
        const double phi = 2.0 * pi_v<double> * k / n;
        pts.push_back(Eigen::Vector2d(R * std::sin(phi), sign * (R - R * std::cos(phi))));
      }
    }
  }
  starts.push_back({MissionPhase::exit, pts.size()});
  detail::add_straight(&pts, 0.0, o.exit_length_m, o.spacing_m, true);
  return detail::finish_path(std::move(pts), starts, o.origin);
}

struct MissionSequencerOptions {
  double window_m = 8.0;  ///< projection searched within +-window_m of the last progress
  bool valid(std::string* why) const {
    if (!(std::isfinite(window_m) && window_m > 0.0)) {
      if (why) *why = "window_m must be finite and > 0";
      return false;
    }
    return true;
  }
};

/// Tracks progress along a MissionPath from poses. The projection is searched only near
/// the last progress, so the skidpad crossing (where five laps meet) never makes it jump.
class MissionSequencer {
 public:
  struct State {
    double progress_m = 0.0;
    MissionPhase phase = MissionPhase::finished;
    int lap = 0;                    ///< 1-based lap of the current circle (skidpad), else 0
    double lateral_offset_m = 0.0;  ///< signed distance from the path (left positive)
  };

  /// `path` must outlive the sequencer. Starts at progress 0 (the path's start). Invalid
  /// options are an error naming the field.
  static Expected<MissionSequencer> create(const MissionPath& path, const MissionSequencerOptions& o) {
    std::string why;
    if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "MissionSequencerOptions: " + why);
    return MissionSequencer(path, o);
  }
  /// With the default options (always valid).
  explicit MissionSequencer(const MissionPath& path) : path_(&path) {}

  /// Poses with non-finite values are ignored (the state is returned unchanged).
  State update(const Pose2d& pose) noexcept {
    if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || path_->spline.empty()) return state_;
    const Eigen::Vector2d q(pose.x, pose.y);
    const double s = path_->spline.project(q, state_.progress_m, opt_.window_m);
    state_.progress_m = s;
    state_.lateral_offset_m = path_->spline.lateral_offset(q, s);
    state_.phase = s >= path_->spline.length_m() - 1e-6 ? MissionPhase::finished : path_->phase_at(s);
    switch (state_.phase) {
      case MissionPhase::right_lap_1:
      case MissionPhase::left_lap_1: state_.lap = 1; break;
      case MissionPhase::right_lap_2:
      case MissionPhase::left_lap_2: state_.lap = 2; break;
      default: state_.lap = 0; break;
    }
    return state_;
  }
  const State& state() const noexcept { return state_; }
  void reset() noexcept { state_ = State{}; }

 private:
  MissionSequencer(const MissionPath& path, const MissionSequencerOptions& o) : path_(&path), opt_(o) {}

  const MissionPath* path_;
  MissionSequencerOptions opt_;
  State state_{};
};

}  // namespace fsd::planning
