// SPDX-License-Identifier: MIT
// Local views from the simulator's cone detector along the true trajectory of the
// oracle driver (issue: range 20 m, 125 deg FOV, 10 % unknown colour, 5 % blue/yellow
// swapped, 5 % misses, 1 false positive per frame): a frame passes when the first 10 m
// of the planned path stay inside the lane. Scored twice: each frame alone, and the same
// frames through a FastSLAM map built at the true pose (the car plans on its map).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "fsd/io/track_io.hpp"
#include "fsd/mission/stack_defaults.hpp"
#include "fsd/planning/centerline.hpp"
#include "fsd/sim/cone_detector_sim.hpp"
#include "fsd/sim/oracle_driver.hpp"
#include "fsd/sim/runner.hpp"
#include "fsd/sim/scenario.hpp"
#include "fsd/sim/track_generator.hpp"
#include "fsd/slam/fast_slam.hpp"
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
  auto oracle = sim::OracleDriver::create(*sc->path, sc->profile, vehicle).value();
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
    t.yaw_rate_radps = row.yaw_rate_radps;
    if (row.vx_mps > 1.0) out.push_back(t);  // moving: the car waits on the line first
  }
  return out;
}

struct Score {
  int frames = 0, passed = 0;
  std::vector<int> failures;
  // Frames whose view holds no gate of the lane (lane_gate_in_view), and how many of them fail.
  int without_lane_gate = 0, failed_without_lane_gate = 0;
  // Passing frames whose path is shorter than the 10 m scored, or follows one boundary.
  int short_passes = 0, one_boundary_passes = 0;
};

/// One detector frame: when and from which truth pose it was taken, and the cones (vehicle
/// frame).
struct Frame {
  double t_s = 0.0;
  Pose2d pose;
  std::vector<Coned> cones;
};

/// A detector reading's cones as the planner takes them (vehicle frame).
std::vector<Coned> detected_cones(const sim::ConeDetection& reading) {
  std::vector<Coned> cones;
  for (const sim::DetectedCone& d : reading.cones) cones.push_back(Coned{d.position_m, d.covariance_m2, d.color, {}});
  return cones;
}

/// The detector's frames along one oracle lap of `track`, with the detector seeded `seed`.
std::vector<Frame> detector_frames(const Track& track, std::uint64_t seed) {
  const std::vector<sim::TruthSample> lap = oracle_lap(track);
  sim::ConeDetectorSim detector = sim::ConeDetectorSim::create(issue_detector(), track, seed).value();
  sim::ConeDetection reading;
  std::vector<Frame> frames;
  for (const sim::TruthSample& t : lap) {
    if (!detector.poll(t, reading)) continue;
    frames.push_back(Frame{t.t_s, t.pose, detected_cones(reading)});
  }
  return frames;
}

/// The same frames with a memory, as the car's planner gets them (the stack plans on its
/// map, not on single frames): each frame goes into the library's FastSLAM, mapping at the
/// true pose (one particle moved exactly along the true trajectory, so this scores the map
/// and not a localisation error), and the planner gets the mapped cones (seen at least
/// twice: association, colour votes, low-quality deletion) inside `view`. Before the lap
/// the car stands on the grid for 1 s (AS Ready lasts at least 5 s) with the detector
/// running on its own seed, so the lap's frames are exactly those of the single-frame score.
std::vector<Frame> mapped_frames(const Track& track, const std::vector<Frame>& frames, std::uint64_t seed,
                                 const LocalViewOptions& view) {
  if (frames.empty()) return {};
  slam::FastSlamOptions o = mission::stack_slam_options();  // one noiseless particle:
  o.particles = 1;
  o.position_noise_m_per_sqrt_s = o.position_noise_per_speed_per_sqrt_s = 0.0;
  o.yaw_noise_rad_per_sqrt_s = o.yaw_noise_per_yaw_rate_per_sqrt_s = 0.0;
  o.exploration_fraction = 0.0;
  auto made = slam::FastSlam::create(o);
  if (!made) {
    ADD_FAILURE() << made.error().message();
    return {};
  }
  slam::FastSlam& slam = *made;
  slam.reserve_map(2048);
  EXPECT_TRUE(slam.reset(frames.front().pose).ok());
  std::vector<slam::ConeObservation> observations;
  auto observe = [&](std::span<const Coned> cones) {
    observations.clear();
    for (const Coned& c : cones) observations.push_back({c.position, c.covariance, c.color});
    EXPECT_EQ(slam.update(observations).status, StatusCode::ok) << track.name;
  };
  sim::ConeDetectorSim grid_detector = sim::ConeDetectorSim::create(issue_detector(), track, seed + 1000).value();
  sim::ConeDetection reading;
  for (int k = 0; k < 100; ++k) {  // 1 s at the first pose of the lap
    sim::TruthSample standing;
    standing.t_s = 0.01 * k;
    standing.pose = frames.front().pose;
    if (!grid_detector.poll(standing, reading)) continue;
    observe(detected_cones(reading));
  }
  std::vector<Coned> map;
  std::vector<Frame> out;
  double max_err = 0.0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (i > 0) {  // the true motion since the last frame (exact under predict's midpoint rule)
      const Pose2d& a = frames[i - 1].pose;
      const Pose2d& b = frames[i].pose;
      const double dt = frames[i].t_s - frames[i - 1].t_s;
      const double dyaw = angle_diff(b.yaw, a.yaw);
      const Eigen::Vector2d d = Pose2d{a.x, a.y, a.yaw + 0.5 * dyaw}.inverse_transform(Eigen::Vector2d(b.x, b.y));
      EXPECT_EQ(slam.predict(dt, d.x() / dt, d.y() / dt, dyaw / dt), StatusCode::ok);
    }
    observe(frames[i].cones);
    slam.copy_best_map(map);
    const Pose2d belief = slam.best_pose();
    max_err = std::max(max_err, std::hypot(belief.x - frames[i].pose.x, belief.y - frames[i].pose.y));
    Eigen::Matrix2d to_world;  // rotates the map's covariances into the vehicle frame
    to_world << std::cos(belief.yaw), -std::sin(belief.yaw), std::sin(belief.yaw), std::cos(belief.yaw);
    Frame f{frames[i].t_s, frames[i].pose, {}};
    for (const Coned& c : map) {
      const Eigen::Vector2d q = belief.inverse_transform(c.position);
      if (view.sees(q)) f.cones.push_back(Coned{q, to_world.transpose() * c.covariance * to_world, c.color, c.belief});
    }
    out.push_back(std::move(f));
  }
  // The map is the track's cones (measured within 2 of the true count on every track).
  std::size_t true_cones = 0;
  for (const auto& cls : track.cones) true_cones += cls.size();
  EXPECT_LE(std::abs(static_cast<double>(map.size()) - static_cast<double>(true_cones)), 0.02 * true_cones)
      << track.name << ": " << map.size() << " mapped cones, " << true_cones << " true";
  EXPECT_LT(max_err, 1e-6) << track.name;  // the mapping pose is the true pose
  return out;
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

/// `variant` names the kind of frames in the output and the figures ("" for single frames).
Score score_frames(const Track& track, const std::vector<Frame>& frames, std::string_view variant,
                   const GateTreeOptions& options = {}) {
  auto planner = GateTreePlanner::create(options);
  EXPECT_TRUE(planner);
  const Lane lane(track);
  const std::vector<Eigen::Vector2d> dense_center = dense_centerline(track);
  Score s;
  for (const Frame& f : frames) {
    const SearchResult r = planner->search(f.cones, Pose2d{});
    const std::vector<Eigen::Vector2d> path = global_path(r.path, f.pose);
    const bool ok = passes(r, path, lane);
    s.passed += ok;
    s.short_passes += ok && r.length_m < 10.0;
    s.one_boundary_passes += ok && r.outcome == SearchOutcome::one_boundary;
    const bool lane_gate =
        lane_gate_in_view(track, f.pose, LocalViewOptions{}, centerline_ahead(dense_center, f.pose, 10.0));
    s.without_lane_gate += !lane_gate;
    if (!ok) {
      s.failed_without_lane_gate += !lane_gate;
      if (figure_wanted(s.frames, s.failures.size(), 3))
        draw_view_failure(track, f.pose, f.cones, path, centerline_ahead(dense_center, f.pose, 20.0),
                          failure_title(r), s.frames, variant);
      s.failures.push_back(s.frames);
    }
    ++s.frames;
  }
  std::printf("%-28s %-6s %4d/%4d frames pass (%6.2f %%)", track.name.c_str(),
              variant.empty() ? "single" : std::string(variant).c_str(), s.passed, s.frames,
              100.0 * s.passed / std::max(1, s.frames));
  for (std::size_t k = 0; k < s.failures.size() && k < 10; ++k) std::printf(" %d", s.failures[k]);
  std::printf("\n    of the passes %d follow one boundary, %d have a path shorter than 10 m", s.one_boundary_passes,
              s.short_passes);
  if (!s.failures.empty())
    std::printf("\n    %d frames have no gate of the lane in view (lane_gate_in_view); %d of the %zu failures are "
                "among them; the other frames pass %.2f %%",
                s.without_lane_gate, s.failed_without_lane_gate, s.failures.size(),
                100.0 * (s.passed - (s.without_lane_gate - s.failed_without_lane_gate)) /
                    std::max(1, s.frames - s.without_lane_gate));
  std::printf("\n");
  return s;
}

/// Each frame alone.
Score score_track(const Track& track, std::uint64_t seed) {
  return score_frames(track, detector_frames(track, seed), "");
}
/// The same frames through the map (mapped_frames): the mapped cones within the detector's
/// range all around the car (as the stack's mapping lap plans, within its local_view_m).
Score score_mapped(const Track& track, std::uint64_t seed) {
  const LocalViewOptions all_round{20.0, 2.0 * pi_v<double>, false};
  return score_frames(track, mapped_frames(track, detector_frames(track, seed), seed, all_round), "mapped");
}
/// The mapped cones inside the camera's own view only (20 m, 125 deg): what the map adds
/// without the cones beside and behind the car.
Score score_mapped_camera_view(const Track& track, std::uint64_t seed) {
  return score_frames(track, mapped_frames(track, detector_frames(track, seed), seed, LocalViewOptions{}), "camera");
}

Track load(const std::string& rel) {
  auto t = io::read_track(data_dir() + "/tracks/" + rel);
  EXPECT_TRUE(t) << rel << ": " << (t ? std::string() : t.error().message());
  return t ? *t : Track{};
}

/// A track and the detector seed of its scored lap.
struct ScoredTrack {
  Track track;
  std::uint64_t seed = 0;
};
/// FSG19, EPFL and the generated tracks 0-9 (the rules-conform layouts).
std::vector<ScoredTrack> rules_conform_tracks() {
  std::vector<ScoredTrack> out;
  out.push_back({load("pacsim/FSG19.yaml"), 1});
  out.push_back({load("track_database/fsds_competition_1_cones.csv"), 2});
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    auto t = sim::generate_track(seed);
    EXPECT_TRUE(t) << (t ? std::string() : t.error().message());
    if (!t) continue;
    t->name = "generated seed " + std::to_string(seed);
    out.push_back({std::move(*t), 100 + seed});
  }
  return out;
}

TEST(DetectorView, SimulatedDetectorOnPublicAndGeneratedTracks) {
  int frames = 0, passed = 0;
  for (const ScoredTrack& t : rules_conform_tracks()) {
    const Score s = score_track(t.track, t.seed);
    frames += s.frames;
    passed += s.passed;
  }
  const double rate = static_cast<double>(passed) / frames;
  std::printf("total %d/%d frames pass (%.2f %%)\n", passed, frames, 100.0 * rate);
  EXPECT_GE(rate, 0.99);  // measured 99.18 % (99.20 % before tight rows, 98.57 % before the one-boundary fallback)
}

// EUFS comp_2021, the frames of the scored lap around the hairpin apex at (29.0, 11.7):
// at a hairpin apex the car heads across the
// stacked lanes. Of its lane only the blue (left) row is in view, its cones about 2 m
// apart: a tight row. Beyond it stands the next lane's blue row, 3 m away, so the gate
// search finds gates of two blue cones between the rows and a path that crosses the
// car's row. The tight row overrides that path: the planner follows the row, 1.5 m
// inside it, and stays in the lane; with tight rows off it does not.
TEST(DetectorView, TightRowKeepsAHairpinApexFrameInItsLane) {
  const Track track = load("eufs_sim/comp_2021.csv");
  const std::vector<Frame> frames = detector_frames(track, 3);  // the seed of the scored lap
  const Eigen::Vector2d apex(29.0, 11.7);  // where the car crosses the apex of the hairpin
  const Lane lane(track);
  auto planner = GateTreePlanner::create();
  auto without = GateTreePlanner::create(without_tight_rows());
  ASSERT_TRUE(planner && without);
  // Frames within 2 m of the apex in which the gate search alone leaves the lane through the
  // next lane's row: the tight row keeps the path in the lane in some of them. Not in all:
  // where the row in view is shorter than a tight row, the search ends without a path
  // (open; the frames are printed).
  int crossing = 0, kept = 0;
  for (const Frame& f : frames) {
    if ((Eigen::Vector2d(f.pose.x, f.pose.y) - apex).norm() > 2.0) continue;
    const SearchResult gates = without->search(f.cones, Pose2d{});
    if (passes(gates, global_path(gates.path, f.pose), lane)) continue;
    ++crossing;
    const SearchResult with_row = planner->search(f.cones, Pose2d{});
    const bool in_lane = with_row.outcome == SearchOutcome::one_boundary &&
                         passes(with_row, global_path(with_row.path, f.pose), lane);
    kept += in_lane ? 1 : 0;
    if (!in_lane) std::printf("  apex frame t %.2f s: %s\n", f.t_s, with_row.message);
  }
  std::printf("  apex frames needing the tight row: %d, kept in the lane: %d\n", crossing, kept);
  EXPECT_GE(crossing, 1) << "no frame near the apex needs the tight row any more";
  EXPECT_GE(kept, 1) << "the tight row keeps no apex frame in its lane";
}

TEST(DetectorView, EufsComp2021IsReportedWithAFloor) {
  // Hairpins with ~1 m inner radius and 5 m gaps: see docs/planning.md.
  const Score s = score_track(load("eufs_sim/comp_2021.csv"), 3);
  // A guard for the two features this track needs: the floor lies above what the planner
  // passes without tight rows or without the one-boundary fallback (docs/planning.md).
  std::printf("comp_2021: %d/%d frames pass\n", s.passed, s.frames);
  EXPECT_GE(static_cast<double>(s.passed) / s.frames, 0.91);
  // The issue's 98 % on the frames whose view holds a gate of the lane: measured 98.47 %
  // (581/590; the oracle's apex-cutting pose leaves 96 frames without one).
  const int answerable = s.frames - s.without_lane_gate;
  const int answerable_passed = s.passed - (s.without_lane_gate - s.failed_without_lane_gate);
  EXPECT_GE(static_cast<double>(answerable_passed) / answerable, 0.98);
}

/// Every track with the frames through the map (the issue's 98 % per track): the planner
/// sees the mapped cones within 20 m around the car.
TEST(DetectorView, MappedFramesOnEveryTrack) {
  std::vector<ScoredTrack> tracks = rules_conform_tracks();
  tracks.push_back({load("eufs_sim/comp_2021.csv"), 3});
  int frames = 0, passed = 0;
  for (const ScoredTrack& t : tracks) {
    const Score s = score_mapped(t.track, t.seed);
    frames += s.frames;
    passed += s.passed;
    EXPECT_GE(static_cast<double>(s.passed) / s.frames, 0.98);  // measured 100 % on every track (comp_2021: seeds 20-29 too)
  }
  std::printf("mapped total %d/%d frames pass (%.2f %%)\n", passed, frames, 100.0 * passed / frames);
  EXPECT_GE(static_cast<double>(passed) / frames, 0.995);  // measured 100 %
}

// The same with only the mapped cones inside the camera's 125 deg view: comp_2021's apex
// frames fail again (the lane turns back beside the car, outside the view), far fewer than
// single frames (the map has the cones a frame missed, its colours voted, no false
// positives seen once).
TEST(DetectorView, MappedFramesInTheCameraViewOnComp2021) {
  const Score s = score_mapped_camera_view(load("eufs_sim/comp_2021.csv"), 3);
  // Measured 98.69 % (677/686; detector seeds 20-29: 98.25-98.83 %).
  EXPECT_GE(static_cast<double>(s.passed) / s.frames, 0.98);
  // Its failures are apex frames without a gate of the lane in view: measured 8 of 9.
  EXPECT_LE(s.failures.size() - static_cast<std::size_t>(s.failed_without_lane_gate), 1u);
}

}  // namespace
