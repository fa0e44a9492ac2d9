// SPDX-License-Identifier: MIT
#pragma once
// A discipline on a track, prepared for the runner: the true centerline as a
// ReferencePath, its QSS speed profile, and the timekeeping lines oriented in
// the driving direction.
#include <memory>
#include <string>
#include <vector>

#include "fsd/core/duplicate_cones.hpp"
#include "fsd/core/geometry_checks.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/sim/discipline.hpp"
#include "fsd/sim/qss_profile.hpp"
#include "fsd/sim/reference_path.hpp"
#include "fsd/sim/timing_cones.hpp"
#include "fsd/sim/track_centerline.hpp"

namespace fsd::sim {

struct TimingLine {
  TimekeepingLine line;
  Eigen::Vector2d forward = Eigen::Vector2d::UnitX();
  double s_m = 0.0;  ///< where it crosses the centerline
};

struct Scenario {
  Discipline discipline = Discipline::trackdrive;
  Track track;
  std::unique_ptr<ReferencePath> path;  // stable address: drivers keep a reference
  QssProfile profile;
  /// trackdrive/autocross/skidpad: [0] = the lap line. acceleration: [0] start, [1] finish.
  std::vector<TimingLine> timing;
};

namespace detail {
inline TimingLine timing_line_at(const ReferencePath& path, double s, double half_width_m) {
  const Eigen::Vector2d c = path.point_at(s);
  const double h = path.heading_at(s);
  const Eigen::Vector2d fwd(std::cos(h), std::sin(h));
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  return {{c + half_width_m * left, c - half_width_m * left}, fwd, s};
}
inline TimingLine orient(const ReferencePath& path, const TimekeepingLine& l) {
  const Eigen::Vector2d mid = 0.5 * (l.a + l.b);
  const PathProjection p = path.project(mid);
  const double h = path.heading_at(p.s_m);
  return {l, Eigen::Vector2d(std::cos(h), std::sin(h)), p.s_m};
}

/// The geometry rules on a centerline given with the track: finite, within
/// the extent (checked with the track), >= 3 distinct points, bounded gaps and length.
inline Status check_given_centerline(const std::vector<CenterlinePoint>& cl, bool closed,
                                     const GeometryLimits& limits) {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(cl.size());
  for (const auto& p : cl) pts.emplace_back(p.x, p.y);
  if (Status s = check_distinct_points(pts, "centerline", limits); !s.ok()) return s;
  return check_polyline(pts, closed, "centerline", limits);
}
}  // namespace detail

struct ScenarioOptions {
  /// Lap events: big orange cones at timekeeping lines that have none (timing_cones.hpp).
  bool mark_timing_lines = true;
  /// What the track must meet (fsd/core/geometry_checks.hpp); the simulator's
  /// default allows at most 20 000 cones.
  GeometryLimits geometry = simulation_geometry_limits();
};

/// Prepares `track` for `discipline`. Fails with a message when the track
/// cannot host it (an open track for trackdrive, no way to find a centerline,
/// geometry outside `options.geometry`: fsd/core/geometry_checks.hpp). Cones listed twice
/// are merged; the boundary lists may be in any order.
inline Expected<Scenario> make_scenario(Track track, Discipline discipline, const VehicleParams& vehicle,
                                        const ScenarioOptions& options = {}) {
  std::string why;
  if (!vehicle.valid(&why)) return Status(StatusCode::invalid_argument, "vehicle parameters: " + why);
  const GeometryLimits& limits = options.geometry;
  if (!limits.valid(&why)) return Status(StatusCode::invalid_argument, "ScenarioOptions::geometry: " + why);
  auto bad_track = [&](const Status& s) {
    return Status(s.code(), "track '" + track.name + "': " + s.message());
  };
  if (Status s = check_track_coordinates(track, limits); !s.ok()) return bad_track(s);
  const bool lap_event = discipline == Discipline::trackdrive || discipline == Discipline::autocross;
  if (lap_event && !track.closed)
    return Status(StatusCode::invalid_argument, std::string(to_string(discipline)) + " needs a closed track, '" +
                                                    track.name + "' is open");
  if (discipline == Discipline::skidpad && !track.centerline)
    return Status(StatusCode::invalid_argument,
                  "skidpad needs a track with its driven centerline (use the built-in skidpad layout)");
  std::vector<CenterlinePoint> centerline;
  if (track.centerline) {
    centerline = *track.centerline;
    if (Status s = detail::check_given_centerline(centerline, lap_event, limits); !s.ok()) return bad_track(s);
  } else {
    auto derived = centerline_from_cones(track, 0.5, limits);
    if (!derived) return bad_track(derived.error());
    centerline = std::move(*derived);
  }
  merge_duplicate_cones(track, limits.duplicate_distance_m);
  auto path = ReferencePath::create(centerline, lap_event);
  if (!path) return Status(path.error().code(), "centerline of '" + track.name + "': " + path.error().message());

  Scenario sc;
  sc.discipline = discipline;
  sc.path = std::make_unique<ReferencePath>(std::move(*path));
  sc.profile = qss_profile(*sc.path, vehicle);
  for (const auto& l : track.timekeeping) sc.timing.push_back(detail::orient(*sc.path, l));
  if (discipline == Discipline::acceleration) {
    // Start line 0.3 m ahead of the start pose, finish 75 m later (FS rules),
    // unless the layout has both lines.
    if (sc.timing.size() < 2) {
      const double s0 = sc.path->project(track.start.translation()).s_m + 0.3;
      sc.timing = {detail::timing_line_at(*sc.path, s0, 3.0), detail::timing_line_at(*sc.path, s0 + 75.0, 3.0)};
    }
    std::sort(sc.timing.begin(), sc.timing.end(), [](const auto& a, const auto& b) { return a.s_m < b.s_m; });
    sc.timing.resize(2);
  } else if (sc.timing.empty()) {
    // No photocells in the file: put the line through the big orange cones, or
    // 1 m after the start.
    double s = sc.path->project(track.start.translation()).s_m + 1.0;
    const auto& big = track.of(ConeColor::orange_big);
    if (!big.empty()) {
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (const auto& k : big) c += k.position;
      s = sc.path->project(c / static_cast<double>(big.size())).s_m;
    }
    sc.timing.push_back(detail::timing_line_at(*sc.path, s, 4.0));
  }
  if (lap_event && options.mark_timing_lines) mark_timing_lines(track, *sc.path);
  sc.track = std::move(track);
  return sc;
}

}  // namespace fsd::sim
