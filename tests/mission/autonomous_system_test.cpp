// SPDX-License-Identifier: MIT
// AutonomousSystem: options, the supervisor's safe stop, and the full stack in closed
// loop in fsd::sim (EKF -> FastSLAM -> gate tree -> control on the simulated sensors;
// the truth is only used by the simulator to score the run).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "data_path.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "fsd/planning/reference_lines.hpp"
#include "fsd/sim.hpp"
#include "counted_step.hpp"
#include "sanitizer_build.hpp"
#include "fsd/closed_loop/slam_driver.hpp"
#include "fsd/closed_loop/stack_driver.hpp"

namespace fsd::mission {
namespace {

TEST(AutonomousSystem, RejectsImpossibleOptionsWithTheReason) {
  AutonomousSystemOptions o;
  o.mission = mission_spec(MissionKind::acceleration);
  o.mission.finish_distance_m = -1.0;
  auto s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("mission spec invalid"), std::string::npos) << s.error().message();
  o = AutonomousSystemOptions{};
  o.mapping.max_speed_mps = std::nan("");
  s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("mapping.max_speed_mps must be finite and > 0"), std::string::npos) << s.error().message();
  o = AutonomousSystemOptions{};
  o.degraded.gnss_lost_slam_noise_scale = 0.5;
  s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("degraded.gnss_lost_slam_noise_scale must be finite and >= 1"), std::string::npos)
      << s.error().message();
  // One bad option at a time: refused with a message naming it.
  const auto expect_refused = [](const std::function<void(AutonomousSystemOptions&)>& set, const std::string& why) {
    AutonomousSystemOptions bad;
    set(bad);
    auto r = AutonomousSystem::create(bad);
    ASSERT_FALSE(r) << why;
    EXPECT_NE(r.error().message().find(why), std::string::npos) << r.error().message();
  };
  for (double f : {-0.1, 1.5, std::nan("")})
    expect_refused([f](AutonomousSystemOptions& b) { b.mapping.swept_path_fraction = f; },
                   "mapping.swept_path_fraction must be in [0, 1]");
  for (double k : {0.5, std::nan("")})
    expect_refused([k](AutonomousSystemOptions& b) { b.degraded.racing_slam_noise_scale = k; },
                   "degraded.racing_slam_noise_scale must be finite and >= 1");
  for (double k : {0.5, std::numeric_limits<double>::infinity()})
    expect_refused([k](AutonomousSystemOptions& b) { b.degraded.mapping_slam_noise_scale = k; },
                   "degraded.mapping_slam_noise_scale must be finite and >= 1");
  expect_refused([](AutonomousSystemOptions& b) { b.mapping.curve_decel_mps2 = -1.0; },
                 "mapping.curve_decel_mps2 must be finite and >= 0");
  expect_refused([](AutonomousSystemOptions& b) { b.mapping.curve_lag_s = std::nan(""); },
                 "mapping.curve_lag_s must be finite and >= 0");
  o = AutonomousSystemOptions{};
  o.supervisor.stall_timeout_s = 0.0;
  s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("supervisor.stall_timeout_s must be finite and > 0"), std::string::npos) << s.error().message();
  for (const double restart : {-1.0, std::nan("")}) {
    o = AutonomousSystemOptions{};
    o.racing.restart_after_s = restart;
    s = AutonomousSystem::create(o);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message().find("racing.restart_after_s must be finite and >= 0"), std::string::npos)
        << s.error().message();
  }
  o = AutonomousSystemOptions{};
  o.racing.lane.margin_m = -0.1;
  s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("racing.lane.margin_m must be finite and >= 0"), std::string::npos)
      << s.error().message();
  o = AutonomousSystemOptions{};
  o.mpc.horizon = 1;
  s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("horizon"), std::string::npos) << s.error().message();
}

AsInputs go() {
  AsInputs a;
  a.asms_on = a.ebs_armed = a.mission_selected = a.go = true;
  return a;
}

TEST(AutonomousSystem, WithoutGnssTheSupervisorStopsAndTriggersTheEbs) {
  auto s = AutonomousSystem::create(AutonomousSystemOptions{});
  ASSERT_TRUE(s) << s.error().message();
  StackInput in;
  in.as = go();
  in.as.go = false;
  in.t_s = 0.0;
  StackOutput out = s->step(in);
  EXPECT_EQ(out.as.state, AsState::ready);
  in.as.go = true;
  in.t_s = 5.0;
  out = s->step(in);
  EXPECT_EQ(out.as.state, AsState::driving);
  EXPECT_EQ(out.force_N, 0.0);  // 3 s hold, no command
  // IMU only, no GNSS fix: the EKF cannot start.
  const std::array<estimation::SensorSample, 1> imu{estimation::ImuYawRateSample{8.5, 0.0, 1e-4}};
  for (double t = 8.0; t <= 10.0 + 1e-9; t += 0.01) {
    in.t_s = t;
    in.samples = imu;
    out = s->step(in);
  }
  EXPECT_EQ(out.fault, StackFault::estimator_invalid);
  EXPECT_STREQ(out.reason, "the EKF is not initialised estimator_timeout_s after the car may move");
  EXPECT_EQ(out.as.state, AsState::emergency);
  EXPECT_TRUE(out.as.trigger_ebs);
  EXPECT_LT(out.force_N, 0.0);
}

TEST(AutonomousSystem, NonFiniteSamplesAreRejectedWithoutAFault) {
  auto s = AutonomousSystem::create(AutonomousSystemOptions{});
  ASSERT_TRUE(s);
  StackInput in;
  in.as = go();
  const std::array<estimation::SensorSample, 2> gnss{
      estimation::GnssPositionSample{0.0, Eigen::Vector2d(1.0, 2.0), Eigen::Matrix2d::Identity() * 1e-4},
      estimation::GnssHeadingSample{0.0, 0.3, 1e-4}};
  in.samples = gnss;
  (void)s->step(in);
  ASSERT_TRUE(s->ekf().initialized());
  const std::array<estimation::SensorSample, 1> bad{estimation::ImuYawRateSample{0.01, std::nan(""), 1e-4}};
  in.samples = bad;
  in.t_s = 0.01;
  const StackOutput out = s->step(in);
  EXPECT_EQ(out.fault, StackFault::none);
  estimation::VehicleEstimate e;
  ASSERT_TRUE(s->ekf().extrapolate(0.01, e));
  EXPECT_TRUE(e.x.allFinite());
  EXPECT_NEAR(e.pose().yaw, 0.3, 1e-6);
}

// A car that does not move although the stack drives it (a blocked drivetrain, or the
// MPC holding it at standstill): the sensors say "at rest" on a straight lane of cones,
// the stack commands a drive force, and after stall_timeout_s of no progress the
// supervisor stops it and triggers the EBS, naming the reason.
TEST(AutonomousSystem, ACarThatDoesNotMoveIsStoppedForNoProgress) {
  AutonomousSystemOptions o;
  auto s = AutonomousSystem::create(o);
  ASSERT_TRUE(s) << s.error().message();
  std::vector<slam::ConeObservation> lane;
  for (double x = 2.0; x < 20.0; x += 4.0)
    for (const auto& [y, c] : {std::pair{1.5, ConeColor::blue}, std::pair{-1.5, ConeColor::yellow}}) {
      slam::ConeObservation ob;
      ob.position_m = Eigen::Vector2d(x, y);
      ob.color = c;
      lane.push_back(ob);
    }
  StackInput in;
  in.as = go();
  double t_move = -1.0, t_fault = -1.0, max_force = 0.0;
  StackOutput out;
  for (int k = 0; k <= 2000; ++k) {  // 10 ms steps: Go at 5 s, may move at 8 s
    const double t = 0.01 * k;
    in.t_s = t;
    in.as.go = t >= 5.0;
    const std::array<estimation::SensorSample, 5> at_rest{
        estimation::GnssPositionSample{t, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity() * 4e-4},
        estimation::GnssHeadingSample{t, 0.0, 1e-4}, estimation::ImuAccelSample{t, Eigen::Vector2d::Zero()},
        estimation::ImuYawRateSample{t, 0.0, 1e-4}, estimation::GssSample{t, Eigen::Vector2d::Zero()}};
    in.samples = at_rest;
    const std::array<ConeFrame, 1> frame{ConeFrame{t, lane}};
    in.cone_frames = k % 10 == 0 ? std::span<const ConeFrame>(frame) : std::span<const ConeFrame>();
    out = s->step(in);
    if (out.phase == StackPhase::mapping && t_move < 0.0) t_move = t;
    if (out.fault == StackFault::none) max_force = std::max(max_force, out.force_N);
    if (out.fault != StackFault::none && t_fault < 0.0) t_fault = t;
  }
  ASSERT_GE(t_move, 8.0);
  EXPECT_GT(max_force, 100.0);  // the stack did try to drive
  EXPECT_EQ(out.fault, StackFault::no_progress);
  EXPECT_STREQ(out.reason, "no progress: the car covered less than stall_distance_m in stall_timeout_s");
  EXPECT_NEAR(t_fault - t_move, o.supervisor.stall_timeout_s, 0.02);
  EXPECT_EQ(out.phase, StackPhase::stopped);
  EXPECT_EQ(out.as.state, AsState::emergency);
  EXPECT_TRUE(out.as.trigger_ebs);
  EXPECT_LT(out.force_N, 0.0);
}

struct StackRun {
  sim::RunResult run;
  StackOutput last;
  int mpc_restarts = 0;
  closed_loop::SlamMapErrors map;  ///< the stack's final map (best particle) against the true cones
  std::optional<planning::CenterlineSpline> centerline;  ///< the racing MPC's, if it started
  control::LaneBoundsProfile lane_bounds;                ///< its lane bounds from the cones, if any
};

StackRun drive(const Track& track, sim::Discipline d, int laps, std::uint64_t seed = 1,
               const std::function<void(AutonomousSystemOptions&)>& tweak = {}) {
  sim::RunOptions opt;
  opt.laps = laps;
  opt.seed = seed;
  StackRun r;
  auto sc = sim::make_scenario(track, d, opt.vehicle);
  EXPECT_TRUE(sc) << sc.error().message();
  if (!sc) return r;
  AutonomousSystemOptions o;
  o.mission = mission_spec(d == sim::Discipline::autocross ? MissionKind::autocross : MissionKind::trackdrive);
  if (d == sim::Discipline::trackdrive) o.mission.laps = laps;
  o.vehicle = opt.vehicle;
  if (tweak) tweak(o);
  auto driver = closed_loop::StackDriver::create(o, opt.sensors);
  EXPECT_TRUE(driver) << driver.error().message();
  if (!driver) return r;
  r.run = sim::run(*sc, *driver, opt);
  r.last = driver->last();
  r.mpc_restarts = driver->stack().mpc_restarts();
  if (const auto& mpc = driver->stack().mpc()) {
    r.centerline = mpc->centerline();
    r.lane_bounds = mpc->lane_bounds();
  }
  std::vector<Coned> map;
  driver->stack().slam().copy_best_map(map);
  const auto truth = sim::world_cones(sc->track);  // the simulator's cones: the file's and the placed ones
  r.map = closed_loop::score_map(map, truth, 1.0);
  std::printf("  %s: %s, laps %zu, lap 1 ratio %.3f, DOO %d, off-course %d, max |e| %.2f m, stack: %s (%s)\n",
              track.name.c_str(), r.run.finished ? "finished" : r.run.dnf_reason.c_str(), r.run.laps.size(),
              r.run.laps.empty() ? 0.0 : r.run.laps[0].ratio, r.run.doo_total, r.run.off_course_total,
              r.run.max_lateral_error_m, std::string(to_string(r.last.fault)).c_str(), r.last.reason);
  for (std::size_t k = 0; k < r.run.laps.size(); ++k)
    if (r.run.laps[k].doo > 0) std::printf("    lap %zu: %d cone(s) hit\n", k + 1, r.run.laps[k].doo);
  for (std::size_t i : r.run.hit_cones)
    std::printf("    hit cone %zu: %s at (%.2f, %.2f)\n", i, std::string(to_string(truth[i].color)).c_str(),
                truth[i].position.x(), truth[i].position.y());
  return r;
}

// Autocross (mapping lap, gate tree on the SLAM map, pure-pursuit tracker): FSG19 and
// three generated tracks.
TEST(AutonomousSystemClosedLoop, AutocrossFinishesWithoutHittingCones) {
  std::vector<Track> tracks{*io::builtin_track("FSG19")};
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto t = sim::generate_track(seed);
    ASSERT_TRUE(t);
    t->name = "generated-" + std::to_string(seed);
    tracks.push_back(*t);
  }
  for (const Track& t : tracks) {
    const StackRun r = drive(t, sim::Discipline::autocross, 1);
    EXPECT_TRUE(r.run.finished) << t.name << ": " << r.run.dnf_reason;
    EXPECT_EQ(r.run.doo_total, 0) << t.name;
    EXPECT_EQ(r.run.off_course_total, 0) << t.name;
    EXPECT_EQ(r.last.fault, StackFault::none) << t.name << ": " << r.last.reason;
    EXPECT_TRUE(r.last.phase == StackPhase::stopping || r.last.phase == StackPhase::stopped) << t.name;
    ASSERT_EQ(r.run.laps.size(), 1u) << t.name;
    EXPECT_LE(r.run.laps[0].ratio, 1.6) << t.name;  // the issue's mapping-lap bound
  }
}

// EUFS comp_2021's 3 m lanes round ~1 m inner-radius hairpins: the front corner of the
// car passes the exit rows with about 0.1 m to spare. Pure pursuit aimed at the first gate
// point beyond its lookahead (gate points 2-6 m apart), turned in late and ran wide out of
// the hairpins: 19 cones. With the lookahead point interpolated on the path 1, and with
// the curve braking (mapping_curve_decel_mps2) as well 0 (docs/missions.md).
TEST(AutonomousSystemClosedLoop, AutocrossOnEufsHairpinsFinishesWithoutHittingCones) {
  auto t = io::read_track(fsd::testing::data_path("tracks/eufs_sim/comp_2021.csv").string());
  ASSERT_TRUE(t) << t.error().message();
  const StackRun r = drive(*t, sim::Discipline::autocross, 1);
  EXPECT_TRUE(r.run.finished) << r.run.dnf_reason;
  EXPECT_EQ(r.run.doo_total, 0);
  EXPECT_EQ(r.run.off_course_total, 0);
  EXPECT_EQ(r.last.fault, StackFault::none) << r.last.reason;
  ASSERT_EQ(r.run.laps.size(), 1u);
  EXPECT_LE(r.run.laps[0].ratio, 1.6);
}

// The mapping lap's map with the GNSS pose: each cone once, within the detector's noise.
// With FastSLAM's motion noise at 1x the cloud could not follow the RTK pose through
// comp_2021's corners at the mapping lap's speed: pose offsets of 0.1-0.25 m were mapped
// as second rows of cones (mapping_slam_noise_scale; docs/missions.md).
TEST(AutonomousSystemClosedLoop, MappingLapMapsEachConeOnceWithTheGnssPose) {
  auto t = io::read_track(fsd::testing::data_path("tracks/eufs_sim/comp_2021.csv").string());
  ASSERT_TRUE(t) << t.error().message();
  const StackRun r = drive(*t, sim::Discipline::autocross, 1);
  std::printf("  map: RMSE %.3f m, %zu mapped, %zu duplicates, %zu missed, %zu false\n", r.map.rmse_m, r.map.mapped,
              r.map.duplicates, r.map.missed, r.map.false_cones);
  EXPECT_TRUE(r.run.finished) << r.run.dnf_reason;
  EXPECT_LE(r.map.rmse_m, 0.1);
  EXPECT_LE(r.map.duplicates, 5u);
  EXPECT_LE(r.map.missed, 3u);
  EXPECT_EQ(r.map.false_cones, 0u);
  if (testing::kSanitizerBuild) return;  // the contrast run: release suite only (time)
  const StackRun narrow = drive(*t, sim::Discipline::autocross, 1, 1,
                                [](AutonomousSystemOptions& o) { o.degraded.mapping_slam_noise_scale = 1.0; });
  std::printf("  1x: map RMSE %.3f m, %zu duplicates\n", narrow.map.rmse_m, narrow.map.duplicates);
  EXPECT_GT(narrow.map.rmse_m, 2.0 * r.map.rmse_m);
  EXPECT_GT(narrow.map.duplicates, 20u);
}

// comp_2021's ~2.5 m centre-radius hairpins need 0.92 of the steering lock. Planned at
// full lock, the car slid wide at ~5 m/s and its front corner hit the outer cone in the
// racing laps (sensor seeds 1, 8, 13: 3, 2 and 2 cones in laps 2-10). With the stack's 5 %
// steering reserve in the plan (stack_mpc_options) the same runs hit nothing.
TEST(AutonomousSystemClosedLoop, SteeringReserveKeepsComp2021HairpinsClean) {
  auto t = io::read_track(fsd::testing::data_path("tracks/eufs_sim/comp_2021.csv").string());
  ASSERT_TRUE(t) << t.error().message();
  const int laps = testing::full_or_sanitized(10, 3);
  int full_lock_hits = 0;
  for (std::uint64_t seed : {1u, 8u, 13u}) {
    const StackRun r = drive(*t, sim::Discipline::trackdrive, laps, seed);
    EXPECT_TRUE(r.run.finished) << seed << ": " << r.run.dnf_reason;
    // The racing laps' cones (this test's claim). A cone hit after the last lap, while the
    // car stops past the line the big orange cones mark, is counted apart: a known, open
    // failure of the stop (docs/missions.md).
    int in_laps = 0;
    for (const auto& l : r.run.laps) in_laps += l.doo;
    EXPECT_EQ(in_laps, 0) << seed;
    EXPECT_LE(r.run.doo_total - in_laps, 1) << seed;
    EXPECT_EQ(r.run.off_course_total, 0) << seed;
    ASSERT_EQ(r.run.laps.size(), static_cast<std::size_t>(laps)) << seed;
    for (std::size_t k = 1; k < r.run.laps.size(); ++k) EXPECT_LE(r.run.laps[k].ratio, 1.25) << seed << " lap " << k + 1;
    if (testing::kSanitizerBuild) continue;  // the contrast: release suite only (time)
    const StackRun at_lock = drive(*t, sim::Discipline::trackdrive, laps, seed,
                                   [](AutonomousSystemOptions& o) { o.mpc.planned_steer_fraction = 1.0; });
    for (std::size_t k = 1; k < at_lock.run.laps.size(); ++k) full_lock_hits += at_lock.run.laps[k].doo;
  }
  if (!testing::kSanitizerBuild) {
    EXPECT_GE(full_lock_hits, 4);  // measured 7
  }
}

Track generated(std::uint64_t seed) {
  auto t = sim::generate_track(seed);
  EXPECT_TRUE(t) << seed;
  Track track = t ? *t : Track{};
  track.name = "generated-" + std::to_string(seed);
  return track;
}

// Trackdrive, 10 laps: lap 1 maps (pure pursuit on the gate tree's local path), laps
// 2-10 race the MPC on the frozen map's centerline with the SLAM pose. FSG19 and
// generated tracks 2 and 5 are the ones the stack left in lap 2 before the EKF's
// process noise was raised (docs/missions.md); the issue's bounds: lap 1 <= 1.6 x and
// laps 2-10 <= 1.25 x the QSS bound of the true centerline.
// 10 laps in the release suite; 3 under AddressSanitizer (mapping lap, MPC take-over and
// a racing lap; sanitizer_build.hpp).
TEST(AutonomousSystemClosedLoop, TrackdriveTenLapsWithinTheIssueBounds) {
  const int laps = testing::full_or_sanitized(10, 3);
  const std::vector<Track> tracks{*io::builtin_track("FSG19"), generated(2), generated(5)};
  for (const Track& t : tracks) {
    const StackRun r = drive(t, sim::Discipline::trackdrive, laps);
    EXPECT_TRUE(r.run.finished) << t.name << ": " << r.run.dnf_reason;
    EXPECT_EQ(r.run.doo_total, 0) << t.name;
    EXPECT_EQ(r.run.off_course_total, 0) << t.name;
    EXPECT_EQ(r.last.fault, StackFault::none) << t.name << ": " << r.last.reason;
    EXPECT_EQ(r.last.laps, laps) << t.name;
    ASSERT_EQ(r.run.laps.size(), static_cast<std::size_t>(laps)) << t.name;
    EXPECT_LE(r.run.laps[0].ratio, 1.6) << t.name;
    for (std::size_t k = 1; k < r.run.laps.size(); ++k) EXPECT_LE(r.run.laps[k].ratio, 1.25) << t.name << " lap " << k + 1;
  }
}

// racing.lane_from_cones: the racing MPC's lane bounds, built from the frozen map's gate
// path, against the lane built on the same spline from all the true cones (each boundary
// in driving order). The gate path's cone lines leave out the cones no gate used, so the
// lane may be narrower than the truth; it must never be wider by more than the map error
// the stack allows (0.10 m), or the bounds would plan the car onto cones.
TEST(AutonomousSystemClosedLoop, LaneFromTheConesIsNeverWiderThanTheTrueLane) {
  const Track t = *io::builtin_track("FSG19");
  const StackRun r = drive(t, sim::Discipline::trackdrive, 2, 1,
                           [](AutonomousSystemOptions& o) { o.racing.lane_from_cones = true; });
  EXPECT_TRUE(r.run.finished) << r.run.dnf_reason;
  EXPECT_EQ(r.run.doo_total, 0);
  ASSERT_TRUE(r.centerline.has_value());
  ASSERT_FALSE(r.lane_bounds.empty());
  const AutonomousSystemOptions o;
  const std::vector<Eigen::Vector2d> points = r.centerline->points();
  const auto left = planning::detail::in_driving_order(t.positions(ConeColor::blue), points, true);
  const auto right = planning::detail::in_driving_order(t.positions(ConeColor::yellow), points, true);
  const auto truth = control::LaneBoundsProfile::build(*r.centerline, left, right, o.vehicle, o.racing.lane);
  ASSERT_TRUE(truth) << truth.error().message();
  double wider = -1e9, narrower = 0.0;
  for (double s = 0.0; s < r.centerline->length_m(); s += 0.5) {
    const control::LaneBounds got = r.lane_bounds.at(s), want = truth->at(s);
    for (const double e : {got.left_m - want.left_m, got.right_m - want.right_m}) {
      wider = std::max(wider, e);
      narrower = std::max(narrower, -e);
    }
  }
  std::printf("  lane from the map vs the true lane: at most %.3f m wider, %.3f m narrower\n", wider, narrower);
  EXPECT_LE(wider, 0.10);
}

TEST(ModuleTiming, QuantilesWithinOneBinOfTheExactOnes) {
  ModuleTiming m;
  EXPECT_EQ(m.median_s(), 0.0);
  // 1, 2, ..., 1000 microseconds: the exact median is 500 us, p99 990 us.
  for (int k = 1; k <= 1000; ++k) m.record(1e-6 * k, k % 100 == 0);
  m.record(std::nan(""));  // not counted
  m.record(-1.0);
  EXPECT_EQ(m.count(), 1000u);
  EXPECT_EQ(m.failures(), 10u);
  const double bin = std::exp2(1.0 / ModuleTiming::kBinsPerOctave);  // one bin's width ratio
  EXPECT_GE(m.median_s(), 500e-6 / bin);
  EXPECT_LE(m.median_s(), 500e-6 * bin);
  EXPECT_GE(m.p99_s(), 990e-6 / bin);
  EXPECT_LE(m.p99_s(), 990e-6 * bin);
  EXPECT_DOUBLE_EQ(m.max_s(), 1e-3);
  EXPECT_NEAR(m.mean_s(), 500.5e-6, 1e-12);
  EXPECT_EQ(ModuleTiming::bin_of(1e-9), 0u);  // below the first bin, and far above the last
  EXPECT_EQ(ModuleTiming::bin_of(1e6), ModuleTiming::kBins - 1);
}

// The stack's step() after set-up: no heap allocation on any control step except the
// one-time racing set-up at the end of lap 1 (map freeze, full-map centerline, spline,
// MPC). The driver is StackDriver's glue with the count taken around step() only.
class CountingStackDriver {
 public:
  explicit CountingStackDriver(closed_loop::StackDriver& d) : driver_(d) {}
  sim::VehicleCommand step(const sim::DriverInput& in) {
    return driver_.step(in, [this, &in](AutonomousSystem& s, const StackInput& x) {
      const StackPhase before = s.phase();
      std::size_t n = 0;
      StackOutput out = counted_step(s, x, n);
      const bool set_up = before == StackPhase::mapping && out.phase == StackPhase::racing;
      (set_up ? set_up_allocations : allocations) += n;
      if (n > 0 && !set_up && first_allocating_t < 0.0) first_allocating_t = in.t_s;
      ++steps;
      return out;
    });
  }
  void request_stop() { driver_.request_stop(); }

  std::size_t allocations = 0, set_up_allocations = 0, steps = 0;
  double first_allocating_t = -1.0;

 private:
  closed_loop::StackDriver& driver_;
};

TEST(AutonomousSystemClosedLoop, StepDoesNotAllocateAfterSetUpAndReportsModuleTimings) {
  sim::RunOptions opt;
  opt.laps = 2;
  const Track track = generated(1);
  auto sc = sim::make_scenario(track, sim::Discipline::trackdrive, opt.vehicle);
  ASSERT_TRUE(sc) << sc.error().message();
  AutonomousSystemOptions o;
  o.mission.laps = 2;
  o.vehicle = opt.vehicle;
  auto driver = closed_loop::StackDriver::create(o, opt.sensors);
  ASSERT_TRUE(driver) << driver.error().message();
  CountingStackDriver d(*driver);
  const sim::RunResult r = sim::run(*sc, d, opt);
  ASSERT_TRUE(r.finished) << r.dnf_reason;
  const AutonomousSystem* stack = &driver->stack();
  // The run ends soon after the last line crossing: the stack is braking or stopped.
  EXPECT_TRUE(driver->last().phase == StackPhase::stopping || driver->last().phase == StackPhase::stopped);
  EXPECT_EQ(driver->last().fault, StackFault::none) << driver->last().reason;
  EXPECT_GT(d.steps, 2000u);
  EXPECT_EQ(d.allocations, 0u) << "first allocating step at t = " << d.first_allocating_t << " s";
  EXPECT_GT(d.set_up_allocations, 0u);  // the racing set-up does allocate (once)

  // Every module ran and its figures are consistent; the run had no module failure
  // except the EKF's steps before its first GNSS fix (none: the fix precedes Go).
  const StackTimings& tm = stack->timings();
  for (const ModuleTiming* m : {&tm.ekf, &tm.slam, &tm.planning, &tm.control}) {
    EXPECT_GT(m->count(), 0u);
    EXPECT_GT(m->median_s(), 0.0);
    EXPECT_LE(m->median_s(), m->p99_s() * (1.0 + 1e-12));
    EXPECT_LE(m->p99_s(), m->max_s() * (1.0 + 1e-12));
  }
  EXPECT_GE(tm.ekf.count(), d.steps);  // one per step
  EXPECT_EQ(tm.control.failures(), static_cast<std::uint64_t>(stack->mpc_failures()));
  EXPECT_EQ(tm.planning.failures() > 0, true) << "the local planner finds no path at the very start (no cones mapped yet)";
  std::printf("  timings [us] median/p99/max (calls, failures): ekf %.1f/%.1f/%.1f (%llu, %llu), slam %.1f/%.1f/%.1f "
              "(%llu, %llu), planning %.1f/%.1f/%.1f (%llu, %llu), control %.1f/%.1f/%.1f (%llu, %llu)\n",
              1e6 * tm.ekf.median_s(), 1e6 * tm.ekf.p99_s(), 1e6 * tm.ekf.max_s(), (unsigned long long)tm.ekf.count(),
              (unsigned long long)tm.ekf.failures(), 1e6 * tm.slam.median_s(), 1e6 * tm.slam.p99_s(),
              1e6 * tm.slam.max_s(), (unsigned long long)tm.slam.count(), (unsigned long long)tm.slam.failures(),
              1e6 * tm.planning.median_s(), 1e6 * tm.planning.p99_s(), 1e6 * tm.planning.max_s(),
              (unsigned long long)tm.planning.count(), (unsigned long long)tm.planning.failures(),
              1e6 * tm.control.median_s(), 1e6 * tm.control.p99_s(), 1e6 * tm.control.max_s(),
              (unsigned long long)tm.control.count(), (unsigned long long)tm.control.failures());
}

}  // namespace
}  // namespace fsd::mission

