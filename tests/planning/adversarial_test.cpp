// SPDX-License-Identifier: MIT
// Hard layouts for the gate-tree search, built from their geometry: a missing cone, a
// hairpin whose returning lane runs 2 m beside it, a slalom-like sinusoidal lane and a
// chicane, and views where only one boundary is visible. Each is run with true colours
// and colour-blind; a pass means the path stays between the boundaries (no crossing) and
// reaches the far end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "fsd/planning/centerline.hpp"
#include "test_tracks.hpp"

namespace {

using namespace fsd;
using namespace fsd::planning;
using namespace fsd::planning::testing;
constexpr double kPi = std::numbers::pi;

// An open lane from a centerline: blue `half_width` to the left, yellow to the right,
// cones every `spacing_m`.
Track lane_from(const std::vector<Eigen::Vector2d>& center, double half_width = 1.75,
                double spacing_m = 3.0) {
  Track t;
  t.closed = false;
  const auto pts = densify(center, false, 0.05);
  double s = 0, next = 0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    if (s >= next) {
      const Eigen::Vector2d d = (pts[i + 1] - pts[i]).normalized();
      const Eigen::Vector2d n(-d.y(), d.x());
      Coned l, r;
      l.position = pts[i] + half_width * n;
      l.color = ConeColor::blue;
      r.position = pts[i] - half_width * n;
      r.color = ConeColor::yellow;
      t.add(l);
      t.add(r);
      next += spacing_m;
    }
    s += (pts[i + 1] - pts[i]).norm();
  }
  t.start = Pose2d{center[0].x(), center[0].y(),
                   std::atan2(center[1].y() - center[0].y(), center[1].x() - center[0].x())};
  return t;
}

void make_blind(Track* t) {
  for (auto& v : t->cones)
    for (auto& c : v) c.color = ConeColor::unknown;
}

struct Outcome {
  bool ok = false;
  int crossings = 0;
  double reach_m = 0;  ///< distance of the path's end from the lane's far end
};

Outcome plan_full(const Track& t, const Eigen::Vector2d& end) {
  auto planner = GateTreePlanner::create();
  EXPECT_TRUE(planner);
  const auto cones = all_cones(t);
  const SearchResult r = planner->search(cones, t.start);
  Outcome o;
  o.ok = r.ok();
  std::vector<Eigen::Vector2d> path;
  for (const PathPoint& p : r.path) path.push_back(p.position);
  if (path.size() >= 2) o.crossings = boundary_crossings(path, false, t);
  o.reach_m = path.empty() ? 1e9 : (path.back() - end).norm();
  return o;
}

// Local views (20 m, 125 deg) every 2 m along the centerline up to 12 m before its end.
struct ViewFailures {
  int poses = 0;
  int no_path = 0;     ///< fewer than 3 gates in view
  int crossings = 0;   ///< the first 10 m of the path cross (or touch) a boundary
  int forbidden = 0;   ///< the first 10 m enter the region `forbidden` (e.g. the returning lane)
};
template <typename Region>
ViewFailures local_views(const Track& t, const std::vector<Eigen::Vector2d>& center, Region forbidden) {
  auto planner = GateTreePlanner::create();
  const auto cones = all_cones(t);
  const auto pts = densify(resample_polyline(center, false, 2.0), false, 2.0);
  std::vector<Coned> seen;
  ViewFailures f;
  double total = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) total += (pts[i] - pts[i - 1]).norm();
  double s = 0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    s += i ? (pts[i] - pts[i - 1]).norm() : 0.0;
    if (s > total - 12.0) break;
    const Eigen::Vector2d d = pts[i + 1] - pts[i];
    const Pose2d pose{pts[i].x(), pts[i].y(), std::atan2(d.y(), d.x())};
    ++f.poses;
    const auto plan = plan_local(cones, pose, LocalViewOptions{}, *planner, &seen);
    if (!plan || plan->outcome == SearchOutcome::too_short || plan->points.size() < 2) {
      ++f.no_path;
      continue;
    }
    std::vector<Eigen::Vector2d> first{plan->points[0]};
    double len = 0;
    for (std::size_t k = 1; k < plan->points.size() && len < 10.0; ++k) {
      len += (plan->points[k] - plan->points[k - 1]).norm();
      first.push_back(plan->points[k]);
    }
    f.crossings += boundary_crossings(first, false, t) > 0;
    bool in = false;
    for (const auto& p : densify(first, false, 0.25)) in |= forbidden(pose, p);
    f.forbidden += in;
  }
  return f;
}

void expect_drivable(const std::vector<Eigen::Vector2d>& center, const char* name, double spacing_m = 3.0) {
  for (bool blind : {false, true}) {
    Track t = lane_from(center, 1.75, spacing_m);
    if (blind) make_blind(&t);
    const Outcome o = plan_full(t, center.back());
    EXPECT_TRUE(o.ok) << name << (blind ? " colour-blind" : "");
    EXPECT_EQ(o.crossings, 0) << name << (blind ? " colour-blind" : "");
    EXPECT_LT(o.reach_m, 4.0) << name << (blind ? " colour-blind" : "");
    const ViewFailures v = local_views(t, center, [](const Pose2d&, const Eigen::Vector2d&) { return false; });
    EXPECT_EQ(v.no_path, 0) << name << (blind ? " colour-blind" : "");
    EXPECT_EQ(v.crossings, 0) << name << (blind ? " colour-blind" : "") << " (of " << v.poses << " views)";
  }
}

TEST(Adversarial, OneMissingConeOnAStraight) {
  std::vector<Eigen::Vector2d> c{{0, 0}, {80, 0}};
  for (bool blind : {false, true}) {
    Track t = lane_from(c, 1.75, 5.0);
    // Remove the left cone at x = 20 m.
    auto& blue = t.cones[static_cast<std::size_t>(ConeColor::blue)];
    const auto before = blue.size();
    std::erase_if(blue, [](const Coned& k) { return std::abs(k.position.x() - 20.0) < 0.1; });
    ASSERT_EQ(blue.size(), before - 1);
    if (blind) make_blind(&t);
    auto planner = GateTreePlanner::create();
    const auto cones = all_cones(t);
    const SearchResult r = planner->search(cones, t.start);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_GT(r.length_m, 50.0);
    // The first 60 m (the last gates of an artificial lane end are end effects).
    for (const PathPoint& p : r.path)
      if (p.position.x() < 60.0) {
        EXPECT_LT(std::abs(p.position.y()), 0.3) << "x = " << p.position.x();
      }
  }
}

TEST(Adversarial, HairpinWithTheReturningLaneTwoMetresAway) {
  // Left U-turn: outer radius 4.5 m (the rules' 9 m minimum outside diameter), inner 1 m;
  // the two lanes' inner (blue) boundaries are 2 m apart.
  std::vector<Eigen::Vector2d> c;
  const double r = 2.75;  // centerline radius
  for (double x = 0; x < 30; x += 1) c.push_back({x, 0});
  for (int k = 0; k <= 36; ++k) {
    const double a = -kPi / 2 + kPi * k / 36.0;
    c.push_back({30 + r * std::cos(a), r + r * std::sin(a)});
  }
  // The returning lane runs on past the start of the first one (a lane end beside the
  // other lane would give the search an artificial U-turn between the two lane ends).
  for (double x = 29; x >= -12; x -= 1) c.push_back({x, 2 * r});
  for (bool blind : {false, true}) {
    Track t = lane_from(c, 1.75, 2.0);
    if (blind) make_blind(&t);
    const Outcome o = plan_full(t, c.back());
    EXPECT_TRUE(o.ok);
    EXPECT_EQ(o.crossings, 0);
    EXPECT_LT(o.reach_m, 4.0);
    // Local views from the first straight: the path never jumps into the returning lane
    // (y > 3.75 before the turn).
    // Near the apex the 125 deg view holds fewer than 3 gates (no path) and at the end of
    // the view the last gate may pair two outer cones (a boundary touch): both counted.
    const ViewFailures v = local_views(t, c, [](const Pose2d& pose, const Eigen::Vector2d& p) {
      return pose.y < 0.5 && pose.x < 28.0 && p.x() < 29.0 && p.y() > 3.75;
    });
    std::printf("hairpin%s: %d views, %d from the first straight into the returning lane, %d no path (apex), %d boundary touches\n",
                blind ? " colour-blind" : "", v.poses, v.forbidden, v.no_path, v.crossings);
    EXPECT_EQ(v.forbidden, 0);
    EXPECT_LE(v.no_path, 2);
    if (!blind) {
      EXPECT_EQ(v.crossings, 0);
    }
  }
}

TEST(Adversarial, SlalomLikeSinusoidalLane) {
  // Lateral amplitude 1.5 m, 20 m period (cones of a slalom 10 m apart, alternating).
  std::vector<Eigen::Vector2d> c;
  for (double x = 0; x <= 80; x += 0.5) c.push_back({x, 1.5 * std::sin(2 * kPi * x / 20.0)});
  expect_drivable(c, "slalom");
}

TEST(Adversarial, Chicane) {
  // 3.5 m sideways shift over 10 m, twice (right then left).
  std::vector<Eigen::Vector2d> c;
  auto shift = [](double u) { return 0.5 - 0.5 * std::cos(kPi * std::clamp(u, 0.0, 1.0)); };
  for (double x = 0; x <= 70; x += 0.5)
    c.push_back({x, -3.5 * shift((x - 15) / 10.0) + 3.5 * shift((x - 40) / 10.0)});
  expect_drivable(c, "chicane");
}

// A left-hand curve (radius 8 m around (0, 9.75)) where the view holds only the blue,
// inner boundary: no gate can be built. The colour says the lane is right of that row, so
// the one-boundary fallback follows it 1.5 m outside: on the circle of radius 9.5 m
// (exactly, for the inner cones of the chain, whose tangent is the chord of their two
// equally spaced neighbours).
std::vector<Coned> arc_of_cones(double side, ConeColor colour) {  // side +1: left of the car
  std::vector<Coned> arc;
  for (int k = 0; k < 8; ++k) {
    const double a = -kPi / 2 + 0.25 * k;  // 2.0 m apart
    Coned c;
    c.position = Eigen::Vector2d(0.0, side * 9.75) + 8.0 * Eigen::Vector2d(std::cos(a), side * std::sin(a));
    c.color = colour;
    arc.push_back(c);
  }
  return arc;
}

// The path of `r` runs on the circle of radius 9.5 m around `centre`, one point per cone.
void expect_on_circle(const SearchResult& r, const Eigen::Vector2d& centre, std::size_t cones) {
  ASSERT_EQ(r.outcome, SearchOutcome::one_boundary) << r.message;
  EXPECT_TRUE(r.ok());
  EXPECT_TRUE(r.status().ok());
  ASSERT_EQ(r.path.size(), cones + 1);
  EXPECT_EQ(r.path[0].gate, kStartPoint);
  double length = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_EQ(r.path[i].gate, kOneBoundaryPoint);
    const double radius = (r.path[i].position - centre).norm();
    if (i > 1 && i + 1 < r.path.size()) {
      EXPECT_NEAR(radius, 9.5, 1e-9) << i;
    } else {
      EXPECT_NEAR(radius, 9.5, 0.05) << i;  // one-sided tangent at the chain's ends
    }
    length += (r.path[i].position - r.path[i - 1].position).norm();
  }
  EXPECT_NEAR(r.length_m, length, 1e-9);
}

TEST(Adversarial, OnlyOneBoundaryVisibleFollowsItOrGivesAClearStatus) {
  auto planner = GateTreePlanner::create();
  // The chain runs through all 8 cones: 8 points after the start pose.
  expect_on_circle(planner->search(arc_of_cones(+1, ConeColor::blue), Pose2d{}), {0.0, 9.75}, 8);
  // Colour-blind, the cones 2 m apart are closer than any gate is wide, so they are one
  // row, and the car is right of it: a left boundary, the same path. Mirrored, the car is
  // left of the row: a right boundary, the path 1.5 m left of it.
  expect_on_circle(planner->search(arc_of_cones(+1, ConeColor::unknown), Pose2d{}), {0.0, 9.75}, 8);
  expect_on_circle(planner->search(arc_of_cones(-1, ConeColor::unknown), Pose2d{}), {0.0, -9.75}, 8);
  // Without the colour-blind row the side is unknown: a clear status, no path.
  auto strict = GateTreePlanner::create(without_tight_rows());
  ASSERT_TRUE(strict);
  const SearchResult blind = strict->search(arc_of_cones(+1, ConeColor::unknown), Pose2d{});
  EXPECT_FALSE(blind.ok());
  EXPECT_TRUE(blind.outcome == SearchOutcome::no_gate_found || blind.outcome == SearchOutcome::too_short)
      << to_string(blind.outcome);
  EXPECT_FALSE(std::string(blind.message).empty());
  EXPECT_FALSE(blind.status().ok());
  // Nor when the cones stand farther apart than tight_row_spacing_m (1.9 m < 2 m).
  GateTreeOptions wide_rows;
  wide_rows.one_boundary.tight_row_spacing_m = 1.9;
  auto wide = GateTreePlanner::create(wide_rows);
  ASSERT_TRUE(wide);
  EXPECT_EQ(wide->search(arc_of_cones(+1, ConeColor::unknown), Pose2d{}).outcome, blind.outcome);
}

// A blue row along y = 1.75 with an unknown cone standing where the path would go
// (x = 20, y = 0.25): the path ends before it instead of running into it.
// The one-boundary path refuses impossible options by itself, naming the field (it
// trusted its caller to have checked them).
TEST(Adversarial, OneBoundaryPathRefusesImpossibleOptions) {
  OneBoundaryOptions o;
  o.min_clearance_m = o.offset_m;
  const auto refused = OneBoundaryPath::create(o, 16);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(refused.error().message().find("min_clearance_m"), std::string::npos) << refused.error().message();
  EXPECT_TRUE(OneBoundaryPath::create(OneBoundaryOptions{}, 16));
}

TEST(Adversarial, OneBoundaryPathEndsBeforeAConeInItsWay) {
  std::vector<Coned> cones;
  for (int i = 1; i <= 9; ++i) {
    Coned c;
    c.position = {4.0 * i, 1.75};
    c.color = ConeColor::blue;
    cones.push_back(c);
  }
  Coned in_the_way;
  in_the_way.position = {20.0, 0.25};
  cones.push_back(in_the_way);
  auto planner = GateTreePlanner::create();
  const SearchResult r = planner->search(cones, Pose2d{});
  ASSERT_EQ(r.outcome, SearchOutcome::one_boundary) << r.message;
  // Points at x = 4, 8, 12, 16, y = 0.25; the one at x = 20 would touch the cone.
  ASSERT_EQ(r.path.size(), 5u);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_NEAR(r.path[i].position.x(), 4.0 * static_cast<double>(i), 1e-12);
    EXPECT_NEAR(r.path[i].position.y(), 0.25, 1e-12);
  }
}

// Two blue rows, as where lanes run side by side: the car's left boundary, cones 2 m
// apart, ends 5 m ahead (the rest out of view), and the next lane's left boundary starts
// 3.9 m on, 3 m to the right, within the row's turn limit. A tight row stays tight, so
// the boundary is the car's row alone and the path runs 1.5 m right of it (y = 0). With
// tight rows off, the chain steps over to the other row and the path follows it into
// the neighbouring lane (y = -3).
TEST(Adversarial, TightRowDoesNotStepOverToTheNextLanesRow) {
  std::vector<Coned> cones;
  auto blue = [&](double x, double y) {
    Coned c;
    c.position = {x, y};
    c.color = ConeColor::blue;
    cones.push_back(c);
  };
  for (double x : {1.0, 3.0, 5.0}) blue(x, 1.5);
  for (double x : {7.5, 9.5, 11.5, 13.5}) blue(x, -1.5);
  auto planner = GateTreePlanner::create();
  ASSERT_TRUE(planner);
  const SearchResult r = planner->search(cones, Pose2d{});
  ASSERT_EQ(r.outcome, SearchOutcome::one_boundary) << r.message;
  ASSERT_EQ(r.path.size(), 4u);  // the start pose and one point per cone of the row
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_NEAR(r.path[i].position.x(), 2.0 * static_cast<double>(i) - 1.0, 1e-12);
    EXPECT_NEAR(r.path[i].position.y(), 0.0, 1e-12);
  }
  auto loose = GateTreePlanner::create(without_tight_rows());
  ASSERT_TRUE(loose);
  const SearchResult jumped = loose->search(cones, Pose2d{});
  ASSERT_EQ(jumped.outcome, SearchOutcome::one_boundary) << jumped.message;
  EXPECT_NEAR(jumped.path.back().position.y(), -3.0, 1e-12);
}

// At the apex of a right-hand hairpin the car heads across the outer (blue) row, which
// runs on to the right and back: its first step turns 110 deg from the car's heading.
// The row is still followed, 1.5 m inside it (the cone moved along the normal of the
// chord through its chain neighbours); with the first step limited to 90 deg there is
// no row and a clear status.
TEST(Adversarial, RowRunningBackBesideTheCarAtAHairpinApex) {
  std::vector<Coned> cones;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(3.0, -1.0), Eigen::Vector2d(2.2, -3.2), Eigen::Vector2d(0.8, -4.8)}) {
    Coned c;
    c.position = p;
    c.color = ConeColor::blue;
    cones.push_back(c);
  }
  auto planner = GateTreePlanner::create();
  ASSERT_TRUE(planner);
  const SearchResult r = planner->search(cones, Pose2d{});
  ASSERT_EQ(r.outcome, SearchOutcome::one_boundary) << r.message;
  ASSERT_EQ(r.path.size(), 4u);
  for (std::size_t i = 0; i < cones.size(); ++i) {
    const Eigen::Vector2d before = cones[i == 0 ? 0 : i - 1].position;
    const Eigen::Vector2d after = cones[i + 1 == cones.size() ? i : i + 1].position;
    const Eigen::Vector2d t = (after - before).normalized();
    const Eigen::Vector2d expected = cones[i].position + 1.5 * Eigen::Vector2d(t.y(), -t.x());  // right of a left row
    EXPECT_NEAR((r.path[i + 1].position - expected).norm(), 0.0, 1e-12) << i;
  }
  EXPECT_GT(r.path[1].position.x(), 0.0);  // the first point is ahead of the car
  GateTreeOptions ninety;
  ninety.one_boundary.first_step_max_turn_rad = std::numbers::pi / 2;
  auto strict = GateTreePlanner::create(ninety);
  ASSERT_TRUE(strict);
  const SearchResult none = strict->search(cones, Pose2d{});
  EXPECT_FALSE(none.ok());
  EXPECT_TRUE(none.outcome == SearchOutcome::no_gate_found || none.outcome == SearchOutcome::too_short)
      << to_string(none.outcome);
}

TEST(Adversarial, NoConesNanConesAndAllConesBehind) {
  auto planner = GateTreePlanner::create();
  std::vector<Coned> none;
  EXPECT_EQ(planner->search(none, Pose2d{}).outcome, SearchOutcome::no_gate_found);
  Track t = lane_from({{0, 0}, {30, 0}});
  auto cones = all_cones(t);
  cones[3].position.y() = std::nan("");
  const SearchResult bad = planner->search(cones, t.start);
  EXPECT_EQ(bad.outcome, SearchOutcome::invalid_input);
  EXPECT_EQ(bad.bad_index, 3u);
  // All cones behind the car: nothing ahead to plan through.
  cones = all_cones(t);
  const SearchResult behind = planner->search(cones, Pose2d{35.0, 0.0, 0.0});
  EXPECT_FALSE(behind.ok());
  EXPECT_EQ(behind.gate_count(), 0u) << to_string(behind.outcome);
}

}  // namespace
