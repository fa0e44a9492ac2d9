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

Score score_track(const Track& track, std::uint64_t seed) {
  const std::vector<sim::TruthSample> lap = oracle_lap(track);
  sim::ConeDetectorSim detector(issue_detector(), track, seed);
  EXPECT_TRUE(detector.status().ok()) << detector.status().message();
  auto planner = GateTreePlanner::create();
  EXPECT_TRUE(planner);
  const Lane lane(track);
  std::vector<Eigen::Vector2d> center = track.centerline ? centerline_points(track) : midline(track);
  orient_centerline(&center, track);
  const std::vector<Eigen::Vector2d> dense_center = resample_polyline(center, true, 2.0);
  sim::ConeDetection frame;
  std::vector<Coned> cones;
  Score s;
  for (const sim::TruthSample& t : lap) {
    if (!detector.poll(t, frame)) continue;
    cones.clear();
    for (const sim::DetectedCone& d : frame.cones) {
      Coned c;
      c.position = d.position_m;
      c.color = d.color;
      cones.push_back(c);
    }
    const SearchResult r = planner->search(cones, Pose2d{});
    std::vector<Eigen::Vector2d> path;
    for (const PathPoint& p : r.path) path.push_back(t.pose.transform(p.position));
    double length = 0;
    const bool ok = r.ok() && first_metres_in_lane(path, lane, 10.0, &length);
    s.passed += ok;
    const bool lane_gate = lane_gate_in_view(track, t.pose, LocalViewOptions{}, centerline_ahead(dense_center, t.pose, 10.0));
    s.without_lane_gate += !lane_gate;
    if (!ok) {
      s.failed_without_lane_gate += !lane_gate;
      if (s.failures.size() < 3) draw_view_failure(track, t.pose, cones, path, s.frames);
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
  EXPECT_GE(rate, 0.99);  // measured 99.20 % (98.57 % before the one-boundary fallback)
}

TEST(DetectorView, EufsComp2021IsReportedWithAFloor) {
  // Hairpins with ~1 m inner radius and 5 m gaps: see docs/planning.md.
  const Score s = score_track(load("eufs_sim/comp_2021.csv"), 3);
  // Measured 88.92 % (84.11 % before the one-boundary fallback, 82.80 % before the retune).
  EXPECT_GE(static_cast<double>(s.passed) / s.frames, 0.889);
  // The issue's 98 % on the frames whose view holds a gate of the lane: measured 98.31 %
  // (580/590; the oracle's apex-cutting pose leaves 96 frames without one).
  const int answerable = s.frames - s.without_lane_gate;
  const int answerable_passed = s.passed - (s.without_lane_gate - s.failed_without_lane_gate);
  EXPECT_GE(static_cast<double>(answerable_passed) / answerable, 0.98);
}

}  // namespace
