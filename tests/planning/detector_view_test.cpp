// Local views from the simulator's cone detector along the true trajectory of the
// oracle driver (issue: range 20 m, 125 deg FOV, 10 % unknown colour, 5 % blue/yellow
// swapped, 5 % misses, 1 false positive per frame): a frame passes when the first 10 m
// of the planned path stay inside the lane.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "fsd/io/track_io.hpp"
#include "fsd/planning/centerline.hpp"
#include "fsd/sim/cone_detector_sim.hpp"
#include "fsd/sim/oracle_driver.hpp"
#include "fsd/sim/runner.hpp"
#include "fsd/sim/scenario.hpp"
#include "fsd/sim/track_generator.hpp"
#include "test_tracks.hpp"

#include "failure_figure.hpp"
#include "lane_gate.hpp"

namespace {

using namespace fsd;
using namespace fsd::planning;
using namespace fsd::planning::testing;

/// The detector the issue describes: one 125 deg / 20 m view (the stereo camera's noise
/// model, 0.4 m radial sigma at 20 m, growing with range squared), no second camera.
sim::ConeDetectorSimOptions issue_detector() {
  sim::ConeDetectorSimOptions o;
  o.schedule.latency_s = 0.0;  // frames are evaluated at the pose they were taken from
  o.near_camera = sim::default_stereo_camera();
  o.near_camera.fov_rad = deg_to_rad(125.0);
  o.near_camera.min_range_m = 0.5;
  o.near_camera.max_range_m = 20.0;
  o.near_camera.miss_probability = 0.05;
  o.stereo_camera.enabled = false;
  o.color_unknown_probability = 0.10;
  o.color_confusion_probability = 0.0;
  o.color_swap_probability = 0.05;
  o.false_positive_mean_per_frame = 1.0;
  return o;
}

/// Truth poses every 50 ms of one oracle lap (autocross).
std::vector<sim::TruthSample> oracle_lap(const Track& track) {
  VehicleParams vehicle;
  auto sc = sim::make_scenario(track, sim::Discipline::autocross, vehicle);
  EXPECT_TRUE(sc) << (sc ? std::string() : sc.error().message());
  if (!sc) return {};
  sim::OracleDriver oracle(*sc->path, sc->profile, vehicle);
  sim::RunOptions opt;
  opt.simulate_sensors = false;
  opt.log_rate_hz = 20.0;
  const sim::RunResult r = sim::run(*sc, oracle, opt);
  EXPECT_TRUE(r.finished) << track.name << ": " << r.dnf_reason;
  std::vector<sim::TruthSample> out;
  for (const sim::LogRow& row : r.log) {
    sim::TruthSample t;
    t.t_s = row.t_s;
    t.pose = Pose2d{row.x_m, row.y_m, row.yaw_rad};
    t.velocity_mps = {row.vx_mps, row.vy_mps};
    if (row.vx_mps > 1.0) out.push_back(t);  // moving: the car waits on the line first
  }
  return out;
}

struct Score {
  int frames = 0, passed = 0;
  std::vector<int> failures;
  // Frames whose view holds no gate of the lane (lane_gate_in_view), and how many of them fail.
  int without_lane_gate = 0, failed_without_lane_gate = 0;
};

/// One detector frame: the truth pose it was taken from and the cones (vehicle frame).
struct Frame {
  Pose2d pose;
  std::vector<Coned> cones;
};

/// The detector's frames along one oracle lap of `track`, with the detector seeded `seed`.
std::vector<Frame> detector_frames(const Track& track, std::uint64_t seed) {
  const std::vector<sim::TruthSample> lap = oracle_lap(track);
  sim::ConeDetectorSim detector(issue_detector(), track, seed);
  EXPECT_TRUE(detector.status().ok()) << detector.status().message();
  sim::ConeDetection reading;
  std::vector<Frame> frames;
  for (const sim::TruthSample& t : lap) {
    if (!detector.poll(t, reading)) continue;
    Frame f{t.pose, {}};
    for (const sim::DetectedCone& d : reading.cones) {
      Coned c;
      c.position = d.position_m;
      c.color = d.color;
      f.cones.push_back(c);
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

/// The true centerline of `track` in driving direction, points 2 m apart.
std::vector<Eigen::Vector2d> dense_centerline(const Track& track) {
  std::vector<Eigen::Vector2d> center = track.centerline ? centerline_points(track) : midline(track);
  orient_centerline(&center, track);
  return resample_polyline(center, true, 2.0);
}

/// The issue's criterion: a usable path whose first 10 m stay in the lane.
bool passes(const SearchResult& r, const std::vector<Eigen::Vector2d>& global, const Lane& lane) {
  double length = 0;
  return r.ok() && first_metres_in_lane(global, lane, 10.0, &length);
}

Score score_track(const Track& track, std::uint64_t seed) {
  auto planner = GateTreePlanner::create();
  EXPECT_TRUE(planner);
  const Lane lane(track);
  const std::vector<Eigen::Vector2d> dense_center = dense_centerline(track);
  Score s;
  for (const Frame& f : detector_frames(track, seed)) {
    const SearchResult r = planner->search(f.cones, Pose2d{});
    const std::vector<Eigen::Vector2d> path = global_path(r.path, f.pose);
    const bool ok = passes(r, path, lane);
    s.passed += ok;
    const bool lane_gate =
        lane_gate_in_view(track, f.pose, LocalViewOptions{}, centerline_ahead(dense_center, f.pose, 10.0));
    s.without_lane_gate += !lane_gate;
    if (!ok) {
      s.failed_without_lane_gate += !lane_gate;
      if (figure_wanted(s.frames, s.failures.size(), 3))
        draw_view_failure(track, f.pose, f.cones, path, centerline_ahead(dense_center, f.pose, 20.0),
                          failure_title(r), s.frames);
      s.failures.push_back(s.frames);
    }
    ++s.frames;
  }
  std::printf("%-28s %4d/%4d frames pass (%6.2f %%)", track.name.c_str(), s.passed, s.frames,
              100.0 * s.passed / std::max(1, s.frames));
  for (std::size_t k = 0; k < s.failures.size() && k < 10; ++k) std::printf(" %d", s.failures[k]);
  if (!s.failures.empty())
    std::printf("\n    %d frames have no gate of the lane in view (lane_gate_in_view); %d of the %zu failures are "
                "among them; the other frames pass %.2f %%",
                s.without_lane_gate, s.failed_without_lane_gate, s.failures.size(),
                100.0 * (s.passed - (s.without_lane_gate - s.failed_without_lane_gate)) /
                    std::max(1, s.frames - s.without_lane_gate));
  std::printf("\n");
  return s;
}

Track load(const std::string& rel) {
  auto t = io::read_track(data_dir() + "/tracks/" + rel);
  EXPECT_TRUE(t) << rel << ": " << (t ? std::string() : t.error().message());
  return t ? *t : Track{};
}

TEST(DetectorView, SimulatedDetectorOnPublicAndGeneratedTracks) {
  int frames = 0, passed = 0;
  auto add = [&](const Score& s) {
    frames += s.frames;
    passed += s.passed;
  };
  add(score_track(load("pacsim/FSG19.yaml"), 1));
  add(score_track(load("track_database/fsds_competition_1_cones.csv"), 2));
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    auto t = sim::generate_track(seed);
    ASSERT_TRUE(t) << (t ? std::string() : t.error().message());
    t->name = "generated seed " + std::to_string(seed);
    add(score_track(*t, 100 + seed));
  }
  const double rate = static_cast<double>(passed) / frames;
  std::printf("total %d/%d frames pass (%.2f %%)\n", passed, frames, 100.0 * rate);
  EXPECT_GE(rate, 0.99);  // measured 99.18 % (99.20 % before tight rows, 98.57 % before the one-boundary fallback)
}

// EUFS comp_2021, frame 275 of the scored lap: at a hairpin apex the car heads across the
// stacked lanes. Of its lane only the blue (left) row is in view, its cones about 2 m
// apart: a tight row. Beyond it stands the next lane's blue row, 3 m away, so the gate
// search finds gates of two blue cones between the rows and a path that crosses the
// car's row. The tight row overrides that path: the planner follows the row, 1.5 m
// inside it, and stays in the lane; with tight rows off it does not.
TEST(DetectorView, TightRowKeepsAHairpinApexFrameInItsLane) {
  const Track track = load("eufs_sim/comp_2021.csv");
  const std::vector<Frame> frames = detector_frames(track, 3);  // the seed of the scored lap
  ASSERT_GT(frames.size(), 275u);
  const Frame& f = frames[275];
  const Lane lane(track);
  auto planner = GateTreePlanner::create();
  auto without = GateTreePlanner::create(without_tight_rows());
  ASSERT_TRUE(planner && without);
  const SearchResult with_row = planner->search(f.cones, Pose2d{});
  EXPECT_EQ(with_row.outcome, SearchOutcome::one_boundary) << with_row.message;
  EXPECT_TRUE(passes(with_row, global_path(with_row.path, f.pose), lane));
  const SearchResult gates = without->search(f.cones, Pose2d{});
  EXPECT_EQ(gates.outcome, SearchOutcome::end_of_gates) << gates.message;
  EXPECT_FALSE(passes(gates, global_path(gates.path, f.pose), lane));
}

TEST(DetectorView, EufsComp2021IsReportedWithAFloor) {
  // Hairpins with ~1 m inner radius and 5 m gaps: see docs/planning.md.
  const Score s = score_track(load("eufs_sim/comp_2021.csv"), 3);
  // Measured 93.73 % (93.15 % before the 120 deg first step of a row, 88.92 % before tight
  // rows, 84.11 % before the one-boundary fallback, 82.80 % before the retune).
  EXPECT_GE(static_cast<double>(s.passed) / s.frames, 0.937);
  // The issue's 98 % on the frames whose view holds a gate of the lane: measured 98.47 %
  // (581/590; the oracle's apex-cutting pose leaves 96 frames without one).
  const int answerable = s.frames - s.without_lane_gate;
  const int answerable_passed = s.passed - (s.without_lane_gate - s.failed_without_lane_gate);
  EXPECT_GE(static_cast<double>(answerable_passed) / answerable, 0.98);
}

}  // namespace
