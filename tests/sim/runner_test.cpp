// SPDX-License-Identifier: MIT
// The closed loop: oracle driver on real layouts, determinism, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "data_path.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/sim.hpp"
#include "sanitizer_build.hpp"

namespace {

using fsd::sim::Discipline;

fsd::sim::RunResult run_oracle(const fsd::Track& track, Discipline d, int laps = 10) {
  fsd::sim::RunOptions opt;
  opt.laps = laps;
  auto sc = fsd::sim::make_scenario(track, d, opt.vehicle);
  EXPECT_TRUE(sc) << sc.error().message();
  if (!sc) return {};
  auto oracle = fsd::sim::OracleDriver::create(*sc->path, sc->profile, opt.vehicle).value();
  return fsd::sim::run(*sc, oracle, opt);
}

class ClosedLayout : public ::testing::TestWithParam<const char*> {};

TEST_P(ClosedLayout, OracleFinishesTenLapsWithoutHittingACone) {
  const auto track = fsd::io::read_track(fsd::testing::data_path(GetParam()));
  ASSERT_TRUE(track) << track.error().message();
  ASSERT_TRUE(track->closed);
  const auto r = run_oracle(*track, Discipline::trackdrive);
  EXPECT_TRUE(r.finished) << r.dnf_reason;
  ASSERT_EQ(r.laps.size(), 10u);
  EXPECT_EQ(r.doo_total, 0);
  EXPECT_EQ(r.off_course_total, 0);
  for (const auto& lap : r.laps) {
    // The oracle drives at 70 % of the QSS profile: laps ~1/0.7 of the bound.
    EXPECT_GT(lap.ratio, 1.3);
    EXPECT_LT(lap.ratio, 1.6);
  }
  // Lap 1 starts at rest 1 m before the line: its standing-start bound is longer than the
  // flying lap (by a few per cent), and the oracle, which starts at rest too, is slower
  // than it. The later laps have none.
  const auto& first = r.laps[0];
  EXPECT_GT(first.standing_bound_s, 1.01 * first.bound_s);
  EXPECT_LT(first.standing_bound_s, 1.10 * first.bound_s);
  EXPECT_GT(first.standing_ratio, 1.0);
  EXPECT_DOUBLE_EQ(first.standing_ratio, first.time_s / first.standing_bound_s);
  for (std::size_t i = 1; i < r.laps.size(); ++i) EXPECT_EQ(r.laps[i].standing_bound_s, 0.0) << "lap " << i + 1;
  EXPECT_LT(r.max_lateral_error_m, 0.5);
}

INSTANTIATE_TEST_SUITE_P(DataTracks, ClosedLayout,
                         ::testing::Values("tracks/pacsim/FSG19.yaml", "tracks/eufs_sim/comp_2021.csv",
                                           "tracks/track_database/fsds_competition_1_cones.csv"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(Runner, AccelerationRunStopsInTheExitLane) {
  const auto track = fsd::io::builtin_track("acceleration");
  ASSERT_TRUE(track);
  const auto r = run_oracle(*track, Discipline::acceleration);
  ASSERT_TRUE(r.finished) << r.dnf_reason;
  ASSERT_EQ(r.laps.size(), 1u);
  EXPECT_TRUE(r.stopped_in_exit_lane);
  EXPECT_EQ(r.doo_total, 0);
  // 75 m from a standing start: slower than the QSS bound, faster than 1.6x it.
  EXPECT_GT(r.time_s, r.laps[0].bound_s);
  EXPECT_LT(r.time_s, 1.6 * r.laps[0].bound_s);
}

TEST(Runner, SameInputsGiveIdenticalLogs) {
  const auto track = fsd::io::builtin_track("FSG19");
  ASSERT_TRUE(track);
  const auto a = run_oracle(*track, Discipline::trackdrive, 1);
  const auto b = run_oracle(*track, Discipline::trackdrive, 1);
  ASSERT_EQ(a.log.size(), b.log.size());
  ASSERT_GT(a.log.size(), 100u);
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    const auto &x = a.log[i], &y = b.log[i];
    ASSERT_TRUE(x.t_s == y.t_s && x.x_m == y.x_m && x.y_m == y.y_m && x.yaw_rad == y.yaw_rad &&
                x.vx_mps == y.vx_mps && x.steer_cmd_rad == y.steer_cmd_rad && x.force_N == y.force_N &&
                x.lap == y.lap)
        << "row " << i;
  }
  EXPECT_EQ(a.time_s, b.time_s);
}

TEST(Runner, BadScenariosAndOptionsAreRejected) {
  const auto accel = fsd::io::builtin_track("acceleration");
  ASSERT_TRUE(accel);
  const fsd::VehicleParams p;
  const auto open = fsd::sim::make_scenario(*accel, Discipline::trackdrive, p);
  ASSERT_FALSE(open);
  EXPECT_NE(open.error().message().find("trackdrive needs a closed track"), std::string::npos);
  fsd::VehicleParams bad = p;
  bad.mass_kg = -1;
  const auto bp = fsd::sim::make_scenario(*accel, Discipline::acceleration, bad);
  ASSERT_FALSE(bp);
  EXPECT_NE(bp.error().message().find("mass_kg"), std::string::npos);
  fsd::sim::RunOptions o;
  std::string why;
  o.laps = 0;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("laps"), std::string::npos);
  o = {};
  o.physics_rate_hz = 150;  // below the 200 Hz the issue requires
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("physics_rate_hz"), std::string::npos);
  o = {};
  o.control_rate_hz = 300;  // 500 / 300 is not an integer
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("multiple"), std::string::npos);
}

}  // namespace

namespace {

TEST(Runner, HandbookSkidpadIsDrivenRightRightLeftLeft) {
  const auto track = fsd::sim::skidpad_layout();
  ASSERT_TRUE(track) << track.error().message();
  const auto r = run_oracle(*track, Discipline::skidpad);
  ASSERT_TRUE(r.finished) << r.dnf_reason;
  ASSERT_TRUE(r.skidpad.sequence_ok) << r.skidpad.error;
  ASSERT_EQ(r.laps.size(), 4u);
  EXPECT_EQ(r.doo_total, 0);
  EXPECT_TRUE(r.stopped_in_exit_lane);
  // Timed laps on a 9.125 m radius circle: between the QSS bound and 1.6x it.
  EXPECT_NEAR(r.skidpad.time_s, 0.5 * (r.laps[1].time_s + r.laps[3].time_s), 1e-12);
  EXPECT_GT(r.laps[1].ratio, 1.0);
  EXPECT_LT(r.laps[1].ratio, 1.6);
}

TEST(Runner, HandbookAccelerationLayout) {
  const auto track = fsd::sim::acceleration_layout();
  ASSERT_TRUE(track) << track.error().message();
  const auto r = run_oracle(*track, Discipline::acceleration);
  ASSERT_TRUE(r.finished) << r.dnf_reason;
  EXPECT_TRUE(r.stopped_in_exit_lane);
  EXPECT_EQ(r.doo_total, 0);
  EXPECT_GT(r.time_s, r.laps.at(0).bound_s);
}

// 100 tracks in the release suite; the first 20 under AddressSanitizer (sanitizer_build.hpp).
TEST(Runner, OracleDrivesOneHundredGeneratedTracksCleanly) {
  int failures = 0;
  const int tracks = fsd::testing::full_or_sanitized(100, 20);
  for (std::uint64_t seed = 0; seed < static_cast<std::uint64_t>(tracks); ++seed) {
    const auto track = fsd::sim::generate_track(seed);
    ASSERT_TRUE(track) << "seed " << seed << ": " << track.error().message();
    const auto r = run_oracle(*track, Discipline::trackdrive);
    const bool ok = r.finished && r.laps.size() == 10 && r.doo_total == 0 && r.off_course_total == 0;
    if (!ok) ++failures;
    EXPECT_TRUE(ok) << "seed " << seed << ": finished " << r.finished << " (" << r.dnf_reason << "), laps "
                    << r.laps.size() << ", DOO " << r.doo_total << ", off-course " << r.off_course_total;
  }
  EXPECT_EQ(failures, 0);
}

// Impossible options never run: every part of the world refuses them when it is made,
// naming the field, and run() reports it as the reason instead of running on them.
TEST(Runner, ImpossibleOptionsAreRefusedNamingTheField) {
  const auto track = fsd::sim::acceleration_layout();
  ASSERT_TRUE(track) << track.error().message();
  fsd::sim::RunOptions opt;
  auto sc = fsd::sim::make_scenario(*track, Discipline::acceleration, opt.vehicle);
  ASSERT_TRUE(sc) << sc.error().message();

  fsd::sim::OracleOptions slow;
  slow.speed_scale = 0.0;
  const auto oracle = fsd::sim::OracleDriver::create(*sc->path, sc->profile, opt.vehicle, slow);
  ASSERT_FALSE(oracle);
  EXPECT_NE(oracle.error().message().find("speed_scale"), std::string::npos) << oracle.error().message();
  fsd::sim::QssProfile empty;
  EXPECT_FALSE(fsd::sim::OracleDriver::create(*sc->path, empty, opt.vehicle));

  fsd::VehicleParams heavy = opt.vehicle;
  heavy.mass_kg = -1.0;
  const auto car = fsd::sim::TruthVehicle::create(heavy, fsd::Pose2d{});
  ASSERT_FALSE(car);
  EXPECT_NE(car.error().message().find("mass_kg"), std::string::npos) << car.error().message();
  EXPECT_FALSE(fsd::sim::TruthVehicle::create(opt.vehicle, fsd::Pose2d{NAN, 0.0, 0.0}));
  EXPECT_TRUE(fsd::sim::TruthVehicle::create(opt.vehicle, fsd::Pose2d{}));

  fsd::sim::SensorSuiteOptions sensors;
  sensors.gss.schedule.rate_hz = 0.0;
  const auto suite = fsd::sim::SensorSuite::create(sensors, fsd::sim::world_cones(sc->track), 1);
  ASSERT_FALSE(suite);
  EXPECT_NE(suite.error().message().find("gss.schedule.rate_hz"), std::string::npos) << suite.error().message();
  std::vector<fsd::sim::WorldCone> nan_world = fsd::sim::world_cones(sc->track);
  nan_world.at(3).position.x() = NAN;
  const auto blind = fsd::sim::SensorSuite::create({}, nan_world, 1);
  ASSERT_FALSE(blind);
  EXPECT_NE(blind.error().message().find("world cone 3"), std::string::npos) << blind.error().message();

  auto driver = fsd::sim::OracleDriver::create(*sc->path, sc->profile, opt.vehicle).value();
  opt.sensors = sensors;
  const auto refused = fsd::sim::run(*sc, driver, opt);
  EXPECT_TRUE(refused.dnf);
  EXPECT_FALSE(refused.finished);
  EXPECT_EQ(refused.sim_time_s, 0.0);
  EXPECT_NE(refused.dnf_reason.find("sensors.gss.schedule.rate_hz"), std::string::npos) << refused.dnf_reason;
  opt = {};
  opt.vehicle = heavy;
  EXPECT_NE(fsd::sim::run(*sc, driver, opt).dnf_reason.find("mass_kg"), std::string::npos);
}

// The log's perception figures count the latest frame by the rule "false: not a real cone;
// wrong colour: a real cone reported with another known colour". With every known colour
// confused and none unknown, every real cone seen is a wrong colour; with no confusion none
// is, and the false ones are exactly the frame's false positives.
TEST(SensorHealth, CountsFalseAndWrongColourConesOfTheLatestFrame) {
  auto sc = fsd::sim::make_scenario(fsd::io::builtin_track("FSG19").value(), Discipline::trackdrive, {});
  ASSERT_TRUE(sc) << sc.error().message();
  for (const bool confused : {true, false}) {
    fsd::sim::SensorSuiteOptions o;
    o.cones.color_unknown_probability = 0.0;
    o.cones.color_confusion_probability = confused ? 1.0 : 0.0;
    o.cones.false_positive_mean_per_frame = confused ? 0.0 : 3.0;
    auto suite = fsd::sim::SensorSuite::create(o, fsd::sim::world_cones(sc->track), 7);
    ASSERT_TRUE(suite) << suite.error().message();
    fsd::sim::TruthSample truth;
    truth.pose = sc->track.start;
    fsd::sim::SensorFrame frame;
    int frames = 0, false_seen = 0, wrong_seen = 0;
    for (int k = 0; k <= 200; ++k) {
      truth.t_s = 0.01 * k;
      suite->poll(truth);
      suite->deliver(truth.t_s, frame);
      if (frame.cones.empty()) continue;
      const auto& cones = frame.cones.back().cones;
      int fp = 0;
      for (const auto& c : cones) fp += c.false_positive ? 1 : 0;
      const auto& h = suite->health();
      ASSERT_EQ(h.cones_seen, static_cast<int>(cones.size()));
      ASSERT_EQ(h.false_cones_seen, fp);
      ASSERT_EQ(h.wrong_colour_seen, confused ? h.cones_seen - fp : 0);
      ++frames;
      false_seen += h.false_cones_seen;
      wrong_seen += h.wrong_colour_seen;
    }
    EXPECT_GT(frames, 30);  // 20 Hz for 2 s
    EXPECT_GT(confused ? wrong_seen : false_seen, 0);
  }
}

}  // namespace
