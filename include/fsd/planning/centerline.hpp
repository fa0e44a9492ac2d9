// SPDX-License-Identifier: MIT
#pragma once
// Entry points for whole tracks and local views (what `fsd-track centerline` and
// `fsd-track plan-local` call): start-pose inference, the full-map centerline, the
// local view of a pose, and a local plan in the global frame.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "fsd/core/angle.hpp"
#include "fsd/core/cone.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
#include "fsd/planning/centerline_spline.hpp"
#include "fsd/planning/gate_tree.hpp"

namespace fsd::planning {

/// Every cone of a track (all classes; virtual boundary points are not cones).
inline std::vector<Coned> all_cones(const Track& track) {
  std::vector<Coned> out;
  out.reserve(track.cone_count());
  for (const auto& v : track.cones) out.insert(out.end(), v.begin(), v.end());
  return out;
}

/// Start pose from the cones: position = centroid of the big orange cones (the start
/// line), heading = local direction of the blue and yellow boundaries in file order (the
/// lap direction). Fails without ≥ 2 big orange cones or without ≥ 2 cones of a boundary.
inline Expected<Pose2d> infer_start_pose(const Track& track) {
  const auto& big = track.of(ConeColor::orange_big);
  if (big.size() < 2)
    return Status(StatusCode::not_found, "cannot infer the start pose: fewer than 2 big orange cones");
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& k : big) c += k.position;
  c /= static_cast<double>(big.size());
  if (!c.allFinite()) return Status(StatusCode::numerical_error, "big orange cone position is not finite");
  Eigen::Vector2d dir = Eigen::Vector2d::Zero();
  for (ConeColor side : {ConeColor::blue, ConeColor::yellow}) {
    const auto& b = track.of(side);
    if (b.size() < 2) continue;
    std::size_t best = 0;
    for (std::size_t i = 1; i < b.size(); ++i)
      if ((b[i].position - c).squaredNorm() < (b[best].position - c).squaredNorm()) best = i;
    const std::size_t n = b.size();
    const std::size_t next = best + 1 < n ? best + 1 : (track.closed ? 0 : best);
    const std::size_t prev = best > 0 ? best - 1 : (track.closed ? n - 1 : best);
    const Eigen::Vector2d d = b[next].position - b[prev].position;
    if (d.allFinite() && d.norm() > 0.0) dir += d.normalized();
  }
  if (!(dir.norm() > 1e-9))
    return Status(StatusCode::not_found, "cannot infer the start heading: no blue or yellow boundary near the start");
  return Pose2d{c.x(), c.y(), std::atan2(dir.y(), dir.x())};
}

enum class StartPoseMode : unsigned char {
  track,      ///< use Track::start
  infer,      ///< infer_start_pose()
  automatic,  ///< infer when Track::start is the identity and the track has big orange cones
};

struct CenterlineOptions {
  GateTreeOptions search{};              ///< the gate-tree search
  double spacing_m = 4.0;                ///< centerline point spacing (paper: 4 m)
  int spline_reparam_iterations = 2;     ///< arc-length refits of the spline
  StartPoseMode start = StartPoseMode::automatic;

  bool valid(std::string* why) const {
    if (!search.valid(why)) return false;
    if (!(std::isfinite(spacing_m) && spacing_m > 0.0)) {
      if (why) *why = "spacing_m must be finite and > 0";
      return false;
    }
    if (spline_reparam_iterations < 0 || spline_reparam_iterations > 10) {
      if (why) *why = "spline_reparam_iterations must be in [0, 10]";
      return false;
    }
    return true;
  }
};

/// A gate of the chosen path, for plots.
struct ChosenGate {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
};

struct TrackCenterline {
  SearchOutcome outcome = SearchOutcome::no_gate_found;
  std::string message;                       ///< why the search stopped
  bool closed = false;                       ///< a full lap was found
  Pose2d start{};                            ///< the start pose used
  std::vector<Eigen::Vector2d> gate_points;  ///< start pose, then the chosen gate midpoints (or one-boundary points)
  std::vector<ChosenGate> gates;             ///< the chosen gates' cones
  std::vector<Eigen::Vector2d> points;       ///< resampled every spacing_m along the spline
  CenterlineSpline spline;                   ///< through gate_points (closed when `closed`)
};

/// Converts a search result into a centerline: the gate polyline (loop-closing point
/// dropped when it duplicates the start), its spline and the points every spacing_m.
inline Expected<TrackCenterline> make_centerline(const SearchResult& r,
                                                 std::span<const Gate> gates,
                                                 std::span<const Coned> cones,
                                                 const CenterlineOptions& options) {
  if (!r.ok() && r.outcome != SearchOutcome::too_short) return r.status();
  TrackCenterline out;
  out.outcome = r.outcome;
  out.message = r.message;
  out.closed = r.closed();
  for (const PathPoint& p : r.path) {
    if (!out.gate_points.empty() && (p.position - out.gate_points.back()).norm() < 1e-6) continue;
    out.gate_points.push_back(p.position);
    if (p.gate >= 0) {
      const Gate& g = gates[static_cast<std::size_t>(p.gate)];
      out.gates.push_back({cones[g.a].position, cones[g.b].position});
    }
  }
  if (out.closed && out.gate_points.size() > 3 &&
      (out.gate_points.back() - out.gate_points.front()).norm() < options.search.close_radius_m)
    out.gate_points.pop_back();
  if (out.gate_points.size() < (out.closed ? 3u : 2u)) {
    out.points = out.gate_points;
    return out;
  }
  auto spline = CenterlineSpline::fit(out.gate_points, out.closed, options.spline_reparam_iterations);
  if (!spline) return spline.error();
  out.spline = std::move(*spline);
  const double L = out.spline.length_m();
  const auto n = static_cast<std::size_t>(std::max(1.0, std::round(L / options.spacing_m)));
  const double step = L / static_cast<double>(n);
  for (std::size_t k = 0; k < (out.closed ? n : n + 1); ++k)
    out.points.push_back(out.spline.position(step * static_cast<double>(k)));
  return out;
}

/// The centerline of a full track map, searched from its start pose (see StartPoseMode).
/// The `fsd-track centerline` entry point.
inline Expected<TrackCenterline> compute_track_centerline(const Track& track,
                                                          const CenterlineOptions& options = {}) {
  std::string why;
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, why);
  Pose2d start = track.start;
  const bool identity = start.x == 0.0 && start.y == 0.0 && start.yaw == 0.0;
  if (options.start == StartPoseMode::infer ||
      (options.start == StartPoseMode::automatic && identity &&
       track.count(ConeColor::orange_big) >= 2)) {
    auto s = infer_start_pose(track);
    if (!s) return s.error();
    start = *s;
  }
  const std::vector<Coned> cones = all_cones(track);
  GateTreeCapacity cap;
  cap.max_cones = std::max<std::size_t>(cones.size(), 2);
  cap.max_gates = std::max<std::size_t>(cones.size() * cones.size() / 2 + 1, 1);
  cap.max_edges = cap.max_gates;  // boundary edges are cone pairs too
  GateTreeOptions search = options.search;
  auto planner = GateTreePlanner::create(search, cap);
  if (!planner) return planner.error();
  const SearchResult r = planner->search(cones, start);
  auto out = make_centerline(r, planner->gates(), cones, options);
  if (out) out->start = start;
  return out;
}

struct LocalViewOptions {
  double range_m = 20.0;                  ///< cones farther than this are not seen
  double fov_rad = deg_to_rad(125.0);     ///< full field of view, centred on the heading
  bool colour_blind = false;              ///< drop every colour (all unknown)

  /// Does the view hold the point `q` (vehicle frame: x ahead, y left)?
  bool sees(const Eigen::Vector2d& q) const noexcept {
    return q.allFinite() && q.squaredNorm() <= range_m * range_m &&
           std::abs(std::atan2(q.y(), q.x())) <= 0.5 * fov_rad;
  }

  bool valid(std::string* why) const {
    if (!(std::isfinite(range_m) && range_m > 0.0)) {
      if (why) *why = "range_m must be finite and > 0";
      return false;
    }
    if (!(std::isfinite(fov_rad) && fov_rad > 0.0 && fov_rad <= 2.0 * pi_v<double>)) {
      if (why) *why = "fov_rad must be in (0, 2 pi]";
      return false;
    }
    return true;
  }
};

/// The cones a car at `pose` sees (range, field of view), in the vehicle frame. `out` is
/// cleared first; with enough capacity reserved nothing is allocated.
inline void select_local_view(std::span<const Coned> cones, const Pose2d& pose,
                              const LocalViewOptions& view, std::vector<Coned>* out) {
  out->clear();
  for (const Coned& c : cones) {
    const Eigen::Vector2d p = pose.inverse_transform(c.position);
    if (!view.sees(p)) continue;
    Coned v = c;
    v.position = p;
    if (view.colour_blind) {
      v.color = ConeColor::unknown;
      v.belief = ColorBelief{};
    }
    out->push_back(v);
  }
}

struct LocalPlan {
  SearchOutcome outcome = SearchOutcome::no_gate_found;
  std::string message;
  std::vector<Eigen::Vector2d> points;  ///< global frame; first point = the pose
  std::size_t cones_in_view = 0;
};

/// Plans from `pose` on the part of `track` the car sees: the `fsd-track plan-local`
/// entry point. `planner` is reused across calls (create it once). Returns an error for
/// bad options or input; a plan whose outcome is not ok (e.g. no gate in view) is a value
/// with that outcome so the caller can print it.
inline Expected<LocalPlan> plan_local(std::span<const Coned> cones, const Pose2d& pose,
                                      const LocalViewOptions& view, GateTreePlanner& planner,
                                      std::vector<Coned>* scratch) {
  std::string why;
  if (!view.valid(&why)) return Status(StatusCode::invalid_argument, why);
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw))
    return Status(StatusCode::invalid_argument, "the pose is not finite");
  select_local_view(cones, pose, view, scratch);
  const SearchResult r = planner.search(*scratch, Pose2d{});
  LocalPlan plan;
  plan.outcome = r.outcome;
  plan.message = r.message;
  plan.cones_in_view = scratch->size();
  for (const PathPoint& p : r.path) plan.points.push_back(pose.transform(p.position));
  return plan;
}

}  // namespace fsd::planning
