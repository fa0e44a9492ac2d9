// SPDX-License-Identifier: MIT
// Local-view evaluation: the car on the true centerline every 2 m, the cones it sees
// within 20 m / 125 deg, the planner run in the vehicle frame; a pose passes when the
// first 10 m of the path stay inside the lane. Perfect cones, true colours and
// colour-blind; plus a quick emulated detector (misses, colour flips, false positives,
// position noise, fixed seed) as a cheap regression check. The detector figure
// uses the simulator's cone detector along the oracle's trajectory: detector_view_test.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>
#include <span>

#include "fsd/planning/centerline.hpp"
#include "fsd/sim/track_generator.hpp"
#include "failure_figure.hpp"
#include "lane_gate.hpp"
#include "test_tracks.hpp"

namespace {

using namespace fsd::planning;
using namespace fsd::planning::testing;
using fsd::ConeColor;
using fsd::Coned;
using fsd::Pose2d;

struct Noise {
  double unknown = 0, swapped = 0, missed = 0;
  int false_positives = 0;
  double sigma_m = 0;
};

struct Eval {
  int poses = 0, passed = 0, shorter = 0;  // shorter: passed with a path < 10 m
  std::vector<int> failures;
  // Per failure: where the path first leaves the lane (m along it; -1 when the search
  // gave no path) and how much of the true centerline ahead is in view (m, continuous).
  std::vector<double> exit_m, visible_m;
  // Per failure: does the view hold a gate of the lane ahead, i.e. could a correct gate
  // path start at all? (See lane_gate_in_view.)
  std::vector<bool> answerable;
  int unanswerable() const {
    int n = 0;
    for (bool a : answerable) n += !a;
    return n;
  }
};

// Distance along `path` at which it first leaves the lane (0.25 m steps), or -1.
double first_exit_m(const std::vector<Eigen::Vector2d>& path, const Lane& lane) {
  double s = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d a = path[i - 1], b = path[i];
    const double seg = (b - a).norm();
    for (double u = 0; u < seg; u += 0.25)
      if (!lane.contains(a + (b - a) * (u / seg))) return s + u;
    s += seg;
  }
  return -1;
}

// Poses every `step_m` along a closed centerline, heading along it.
std::vector<Pose2d> poses_along(const std::vector<Eigen::Vector2d>& center, double step_m) {
  const auto dense = resample_polyline(center, true, step_m);
  std::vector<Pose2d> out;
  for (std::size_t i = 0; i < dense.size(); ++i) {
    const Eigen::Vector2d d = dense[(i + 1) % dense.size()] - dense[(i + dense.size() - 1) % dense.size()];
    out.push_back({dense[i].x(), dense[i].y(), std::atan2(d.y(), d.x())});
  }
  return out;
}

Eval evaluate(const fsd::Track& t, const std::vector<Eigen::Vector2d>& center, bool blind,
              const Noise& noise, unsigned seed = 42) {
  const std::vector<Coned> all = all_cones(t);
  const Lane lane(t);
  auto planner = GateTreePlanner::create();
  EXPECT_TRUE(planner);
  LocalViewOptions view;
  view.colour_blind = blind;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Coned> seen;
  Eval e;
  int i = 0;
  const std::vector<Pose2d> poses = poses_along(center, 2.0);
  // The true centerline from pose i0 on, `length_m` long (the poses are 2 m apart).
  auto centre_ahead = [&](std::size_t i0, double length_m) {
    std::vector<Eigen::Vector2d> ahead;
    for (std::size_t k = 0; 2.0 * static_cast<double>(k) <= length_m; ++k) {
      const Pose2d& q = poses[(i0 + k) % poses.size()];
      ahead.emplace_back(q.x, q.y);
    }
    return ahead;
  };
  // Length of the true centerline ahead of pose i that stays in view without a break.
  auto visible_lane_m = [&](std::size_t i0) {
    const Pose2d& p0 = poses[i0];
    double len = 0;
    for (std::size_t k = 1; k < poses.size(); ++k) {
      const Eigen::Vector2d q = p0.inverse_transform(
          Eigen::Vector2d(poses[(i0 + k) % poses.size()].x, poses[(i0 + k) % poses.size()].y));
      if (!view.sees(q)) break;
      len += 2.0;
    }
    return len;
  };
  for (const Pose2d& pose : poses) {
    select_local_view(all, pose, view, &seen);
    // Emulated detector.
    std::vector<Coned> det;
    for (Coned c : seen) {
      if (uni(rng) < noise.missed) continue;
      c.position += noise.sigma_m * Eigen::Vector2d(gauss(rng), gauss(rng));
      const double u = uni(rng);
      if (!blind && u < noise.unknown) {
        c.color = ConeColor::unknown;
      } else if (!blind && u < noise.unknown + noise.swapped) {
        c.color = c.color == ConeColor::blue     ? ConeColor::yellow
                  : c.color == ConeColor::yellow ? ConeColor::blue
                                                 : c.color;
      }
      det.push_back(c);
    }
    for (int k = 0; k < noise.false_positives; ++k) {
      const double r = 3.0 + 17.0 * uni(rng), a = (uni(rng) - 0.5) * view.fov_rad;
      Coned fp;
      fp.position = r * Eigen::Vector2d(std::cos(a), std::sin(a));
      fp.color = blind ? ConeColor::unknown : (uni(rng) < 0.5 ? ConeColor::blue : ConeColor::yellow);
      det.push_back(fp);
    }
    const SearchResult r = planner->search(det, Pose2d{});
    const std::vector<Eigen::Vector2d> path = global_path(r.path, pose);
    ++e.poses;
    double length = 0;
    if (r.ok() && first_metres_in_lane(path, lane, 10.0, &length)) {
      ++e.passed;
      e.shorter += length < 10.0;
    } else {
      if (figure_wanted(i, e.failures.size(), 12))
        draw_view_failure(t, pose, det, path, centre_ahead(static_cast<std::size_t>(i), 20.0), failure_title(r),
                          i);
      e.failures.push_back(i);
      e.exit_m.push_back(r.ok() ? first_exit_m(path, lane) : -1.0);
      e.visible_m.push_back(visible_lane_m(static_cast<std::size_t>(i)));
      e.answerable.push_back(lane_gate_in_view(t, pose, view, centre_ahead(static_cast<std::size_t>(i), 10.0)));
    }
    ++i;
  }
  return e;
}

void report(const char* name, const Eval& e) {
  std::printf("%-44s %4d/%4d poses pass (%6.2f %%), %3d of them with a path < 10 m", name, e.passed,
              e.poses, 100.0 * e.passed / e.poses, e.shorter);
  if (!e.failures.empty()) {
    std::printf("  failures at pose:");
    for (std::size_t k = 0; k < e.failures.size() && k < 12; ++k) std::printf(" %d", e.failures[k]);
    // Does the path leave the lane within the part of the lane that is in view? Then the
    // failure is the planner's, not an artefact of a view that ends before 10 m.
    // (A looser score that checks only the visible part of the lane would pass the
    // others; it is printed for comparison, not asserted: those paths still cross a row of
    // cones the car can see.)
    int within = 0, beyond = 0;
    for (std::size_t k = 0; k < e.failures.size(); ++k) {
      within += e.exit_m[k] >= 0 && e.exit_m[k] <= e.visible_m[k];
      beyond += e.exit_m[k] > e.visible_m[k];
    }
    std::printf("\n    %zu failures: %d leave the lane within the visible lane, %d beyond it "
                "(scoring only the visible lane: %.2f %%; exit m / visible m:",
                e.failures.size(), within, beyond, 100.0 * (e.passed + beyond) / e.poses);
    for (std::size_t k = 0; k < e.failures.size() && k < 12; ++k)
      std::printf(" %.1f/%.0f", e.exit_m[k], e.visible_m[k]);
    std::printf(")");
    std::printf("\n    %d of the failures have no gate of the lane ahead in view (lane_gate_in_view): "
                "%d/%d = %.2f %% of the other poses pass",
                e.unanswerable(), e.passed, e.poses - e.unanswerable(),
                100.0 * e.passed / (e.poses - e.unanswerable()));
  }
  std::printf("\n");
}

struct Case {
  const char* name;
  fsd::Track track;
  std::vector<Eigen::Vector2d> center;
};

const std::vector<Case>& cases() {
  static const std::vector<Case> c = [] {
    std::vector<Case> v;
    const std::string d = data_dir() + "/tracks/";
    fsd::Track epfl = read_epfl(d + "track_database/fsds_competition_1");
    v.push_back({"EPFL fsds_competition_1", epfl, centerline_points(epfl)});
    fsd::Track fsg = read_pacsim(d + "pacsim/FSG19.yaml");
    v.push_back({"PacSim FSG19", fsg, midline(fsg)});
    fsd::Track eufs = read_eufs(d + "eufs_sim/comp_2021.csv");
    v.push_back({"EUFS comp_2021", eufs, midline(eufs)});
    for (Case& k : v) orient_centerline(&k.center, k.track);
    // Generated tracks carry their true centerline (fsd::sim's generator).
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
      auto g = fsd::sim::generate_track(seed);
      if (!g) continue;  // TrackFilesParseAsExpected counts them
      v.push_back({"generated", *g, centerline_points(*g)});
    }
    return v;
  }();
  return c;
}

TEST(LocalView, TrackFilesParseAsExpected) {
  EXPECT_EQ(cases().size(), 13u);  // 3 public layouts + 10 generated tracks
  for (const Case& c : cases()) {
    EXPECT_GT(c.track.count(ConeColor::blue), 50u) << c.name;
    EXPECT_GT(c.track.count(ConeColor::yellow), 50u) << c.name;
    // The stand-in centerline lies in the lane.
    int out = 0;
    for (const auto& p : c.center) out += !in_lane(p, c.track);
    EXPECT_EQ(out, 0) << c.name;
  }
}

// Every layout carries the thresholds, with true colours and colour-blind. EUFS
// comp_2021 (hairpins with a ~1 m inner radius, parallel lanes 2 m apart, the
// continuation often outside the 125 deg view) is reported apart: 3 of its poses hold no
// gate of the lane at all, only the outer row, and pass through the one-boundary fallback
// (the row's colour or, colour-blind, the colour-blind row): see docs/planning.md.
struct Totals {
  int passed = 0, poses = 0, eufs_passed = 0, eufs_poses = 0, gen_passed = 0, gen_poses = 0;
  double main() const { return static_cast<double>(passed) / poses; }
  double eufs() const { return static_cast<double>(eufs_passed) / eufs_poses; }
  double generated() const { return static_cast<double>(gen_passed) / gen_poses; }
};
Totals run_all(bool blind, const Noise& n, const char* what) {
  Totals t;
  Eval generated;
  for (const Case& c : cases()) {
    const Eval e = evaluate(c.track, c.center, blind, n);
    if (std::string(c.name) == "generated") {
      generated.poses += e.poses;
      generated.passed += e.passed;
      generated.shorter += e.shorter;
      for (int f : e.failures) generated.failures.push_back(f);
      generated.exit_m.insert(generated.exit_m.end(), e.exit_m.begin(), e.exit_m.end());
      generated.visible_m.insert(generated.visible_m.end(), e.visible_m.begin(), e.visible_m.end());
      generated.answerable.insert(generated.answerable.end(), e.answerable.begin(), e.answerable.end());
    } else {
      report((std::string(c.name) + " " + what).c_str(), e);
    }
    const bool eufs = std::string(c.name).rfind("EUFS", 0) == 0;
    const bool gen = std::string(c.name) == "generated";
    (eufs ? t.eufs_passed : gen ? t.gen_passed : t.passed) += e.passed;
    (eufs ? t.eufs_poses : gen ? t.gen_poses : t.poses) += e.poses;
  }
  report((std::string("10 generated tracks ") + what).c_str(), generated);
  return t;
}

TEST(LocalView, PerfectConesTrueColours) {
  const Totals t = run_all(false, {}, "colours");
  EXPECT_EQ(t.passed, t.poses);
  EXPECT_EQ(t.gen_passed, t.gen_poses);
  // Measured 100 % (131/131; 99.24 % before same-colour row edges, 97.71 % before the
  // one-boundary fallback, 95.42 % before the departure limit, 92.37 % before boundary
  // edges).
  EXPECT_EQ(t.eufs_passed, t.eufs_poses);
}

TEST(LocalView, PerfectConesColourBlind) {
  const Totals t = run_all(true, {}, "colour-blind");
  EXPECT_GE(t.main(), 0.996);
  // Measured 100 % (1417/1417; 96.47 % before dead ends at the edge of the view were
  // allowed to compete with full-depth paths, see GateTreeOptions::view_end_level_cost).
  EXPECT_GE(t.generated(), 0.996);
  // Measured 100 % (131/131; 97.71 % before the colour-blind row, 92.37 % before the
  // departure limit, 2.6 m gates and the stronger near-step term).
  EXPECT_GE(t.eufs(), 0.996);
}

// One EUFS comp_2021 local view (true colours, the default view), for the single-pose tests.
struct EufsView {
  const Case& eufs = cases()[2];
  const Lane lane{eufs.track};
  Pose2d pose;
  std::vector<Coned> seen;
  explicit EufsView(std::size_t i) : pose(poses_along(eufs.center, 2.0).at(i)) {
    select_local_view(all_cones(eufs.track), pose, LocalViewOptions{}, &seen);
  }
  /// Do the first 10 m of a path planned in this view (vehicle frame) stay in the lane?
  bool starts_in_lane(std::span<const PathPoint> path) const {
    double length = 0;
    return first_metres_in_lane(global_path(path, pose), lane, 10.0, &length);
  }
};

// EUFS comp_2021, pose 51 (true colours): the car at the entry of a ~1 m inner-radius
// hairpin, the lane after the apex outside the view. Without the departure limit the
// path rounds the apex and then leaves the last apex gate almost along its own line
// (87 deg off its normal, 0.13 m past its outer cone) into the next lane; with it, the
// path stops at the apex. Every step of the kept path leaves its gate within the limit
// (recomputed here from the gates' cones).
TEST(LocalView, DepartureLimitStopsAtAHairpinApex) {
  const EufsView view(51);
  ASSERT_STREQ(view.eufs.name, "EUFS comp_2021");
  const std::vector<Coned>& seen = view.seen;
  auto plan = [&](const GateTreeOptions& o, double* worst_departure_deg) {
    auto planner = GateTreePlanner::create(o);
    EXPECT_TRUE(planner);
    const SearchResult r = planner->search(seen, Pose2d{});
    EXPECT_TRUE(r.ok()) << r.message;
    *worst_departure_deg = 0;
    for (std::size_t k = 1; k + 1 < r.path.size(); ++k) {
      const Gate& g = planner->gates()[static_cast<std::size_t>(r.path[k].gate)];
      const Eigen::Vector2d side = seen[g.b].position - seen[g.a].position;
      const Eigen::Vector2d step = r.path[k + 1].position - r.path[k].position;
      const double c = std::abs(step.dot(side)) / (step.norm() * side.norm());  // sin(departure)
      *worst_departure_deg = std::max(*worst_departure_deg, std::asin(std::min(c, 1.0)) * 180 / std::numbers::pi);
    }
    return view.starts_in_lane(r.path);
  };
  double worst = 0;
  EXPECT_TRUE(plan(GateTreeOptions{}, &worst));
  EXPECT_LE(worst, 60.0 + 1e-9);
  GateTreeOptions off;
  off.max_departure_angle_rad = std::numbers::pi / 2;
  EXPECT_FALSE(plan(off, &worst));
  EXPECT_GT(worst, 80.0);
  std::printf("  without the limit the worst departure is %.1f deg\n", worst);
}

// EUFS comp_2021, pose 52 (true colours): just past a hairpin apex only blue rows and the
// yellow row of a lane two rows away are in view. Without same-colour row edges the
// path steps through a 1.91 m gap of the blue row (wider than boundary_edge_m) to a
// blue|blue gate and on into that lane. With them (2 m) that step crosses the row; what
// is left are same-colour gates along the row, so the one-boundary fallback follows the
// blue row, and stays in the lane. The blue row's cones stand 1.8-2.4 m apart, a tight
// row: without the row edges the gate path crosses it, and the tight row alone keeps the
// car in the lane too. Without both, the path leaves the lane.
TEST(LocalView, SameColourRowEdgeKeepsAHairpinExitInItsLane) {
  const EufsView view(52);
  ASSERT_STREQ(view.eufs.name, "EUFS comp_2021");
  auto in_lane = [&](const GateTreeOptions& o, SearchOutcome expected) {
    auto planner = GateTreePlanner::create(o);
    EXPECT_TRUE(planner);
    const SearchResult r = planner->search(view.seen, Pose2d{});
    EXPECT_EQ(r.outcome, expected) << r.message;
    return view.starts_in_lane(r.path);
  };
  EXPECT_TRUE(in_lane(GateTreeOptions{}, SearchOutcome::one_boundary));
  GateTreeOptions no_row_edge;
  no_row_edge.same_color_row_edge_m = 0.0;
  EXPECT_TRUE(in_lane(no_row_edge, SearchOutcome::one_boundary));
  EXPECT_FALSE(in_lane(without_tight_rows(no_row_edge), SearchOutcome::end_of_gates));
}

// EUFS comp_2021, poses 52, 86 and 103 colour-blind: just past a hairpin apex the view
// holds no gate of the lane (lane_gate_in_view), only the outer row ahead, its cones about
// 2 m apart, and rows of the neighbouring lanes beyond it. The gate search finds gates
// beyond the outer row. The colour-blind row (cones closer than any gate is wide, the car
// on its right or left) says the lane is on the car's side of it, so the planner follows
// that row instead, and stays in the lane; without it, every path leaves the lane.
TEST(LocalView, ColourBlindRowKeepsHairpinExitsInTheirLane) {
  for (std::size_t pose : {52u, 86u, 103u}) {
    EufsView view(pose);
    ASSERT_STREQ(view.eufs.name, "EUFS comp_2021");
    for (Coned& c : view.seen) c.color = ConeColor::unknown;
    auto planner = GateTreePlanner::create();
    auto without_row = GateTreePlanner::create(without_tight_rows());
    ASSERT_TRUE(planner && without_row);
    // (A result's path points into its planner: both planners outlive the checks.)
    const SearchResult with_row = planner->search(view.seen, Pose2d{});
    EXPECT_EQ(with_row.outcome, SearchOutcome::one_boundary) << pose << ": " << with_row.message;
    EXPECT_TRUE(view.starts_in_lane(with_row.path)) << pose;
    const SearchResult gates_only = without_row->search(view.seen, Pose2d{});
    EXPECT_TRUE(gates_only.ok()) << pose << ": " << gates_only.message;
    EXPECT_FALSE(view.starts_in_lane(gates_only.path)) << pose;
  }
}

TEST(LocalView, EmulatedDetectorNoise) {
  // 10 % unknown colour, 5 % swapped colour, 5 % misses, 1 false positive per frame,
  // 5 cm position noise: a regression floor (measured 99.38 % on EPFL + FSG19, 98.75 %
  // before the one-boundary fallback). The issue's >= 98 % is asserted with the
  // simulator's detector in detector_view_test.cpp.
  const Totals t = run_all(false, Noise{0.10, 0.05, 0.05, 1, 0.05}, "emulated detector");
  EXPECT_GE(t.main(), 0.99);
  EXPECT_GE(t.generated(), 0.997);  // measured 99.72 % (99.44 % before the fallback, 99.08 % before the departure limit)
  EXPECT_GE(t.eufs(), 0.977);        // measured 97.71 % (96.95 % before the fallback, 90.84 % before the limit)
}

}  // namespace
