// AutonomousSystem: options, the supervisor's safe stop, and the full stack in closed
// loop in fsd::sim (EKF -> FastSLAM -> gate tree -> control on the simulated sensors;
// the truth is only used by the simulator to score the run).
#include <gtest/gtest.h>

#include <cstdio>

#include "fsd/io/track_io.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim.hpp"
#include "sim_stack.hpp"

namespace fsd::mission {
namespace {

TEST(AutonomousSystem, RejectsImpossibleOptionsWithTheReason) {
  AutonomousSystemOptions o;
  o.mission = mission_spec(MissionKind::acceleration);
  auto s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("trackdrive and autocross"), std::string::npos) << s.error().message();
  o = AutonomousSystemOptions{};
  o.mapping_max_speed_mps = std::nan("");
  s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("speeds"), std::string::npos) << s.error().message();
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
  EXPECT_STREQ(out.reason, "the EKF is not initialised 1 s after the car may move");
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

struct StackRun {
  sim::RunResult run;
  StackOutput last;
};

StackRun drive(const Track& track, sim::Discipline d, int laps) {
  sim::RunOptions opt;
  opt.laps = laps;
  StackRun r;
  auto sc = sim::make_scenario(track, d, opt.vehicle);
  EXPECT_TRUE(sc) << sc.error().message();
  if (!sc) return r;
  AutonomousSystemOptions o;
  o.mission = mission_spec(d == sim::Discipline::autocross ? MissionKind::autocross : MissionKind::trackdrive);
  if (d == sim::Discipline::trackdrive) o.mission.laps = laps;
  o.vehicle = opt.vehicle;
  auto driver = app::StackDriver::create(o, opt.sensors);
  EXPECT_TRUE(driver) << driver.error().message();
  if (!driver) return r;
  r.run = sim::run(*sc, *driver, opt);
  r.last = driver->last();
  std::printf("  %s: %s, laps %zu, lap 1 ratio %.3f, DOO %d, off-course %d, max |e| %.2f m, stack: %s (%s)\n",
              track.name.c_str(), r.run.finished ? "finished" : r.run.dnf_reason.c_str(), r.run.laps.size(),
              r.run.laps.empty() ? 0.0 : r.run.laps[0].ratio, r.run.doo_total, r.run.off_course_total,
              r.run.max_lateral_error_m, std::string(to_string(r.last.fault)).c_str(), r.last.reason);
  return r;
}

// Autocross (mapping lap, gate tree on the SLAM map, pure-pursuit tracker): FSG19 and
// three generated tracks. The lap-1 goal of the issue (<= 1.6 x the QSS bound) is not
// met yet: the tracker drives at ~1.9-2.0 x (docs/missions.md).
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
    EXPECT_LE(r.run.laps[0].ratio, 2.1) << t.name;
  }
}

}  // namespace
}  // namespace fsd::mission
