// SPDX-License-Identifier: MIT
// The stack's parts, each alone against hand-computed values: GNSS pose pairing, the
// start-pose average, the lap counter, the supervisor, the degraded-sensor rules, the SLAM
// time alignment and the mission-path runner.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fsd/mission/degraded_sensors.hpp"
#include "fsd/mission/gnss_pose.hpp"
#include "fsd/mission/lap_counter.hpp"
#include "fsd/mission/mission_path_runner.hpp"
#include "fsd/mission/racing_mpc.hpp"
#include "fsd/mission/slam_time_aligner.hpp"
#include "fsd/mission/start_pose_average.hpp"
#include "fsd/mission/supervisor.hpp"

namespace fsd::mission {
namespace {

using estimation::GnssHeadingSample;
using estimation::GnssPositionSample;
using estimation::GssSample;

GnssPositionSample position(double t, double x, double y, double var_x = 0.04, double var_y = 0.09) {
  GnssPositionSample p;
  p.t_s = t;
  p.position_m = {x, y};
  p.cov_m2 = Eigen::Matrix2d::Zero();
  p.cov_m2(0, 0) = var_x;
  p.cov_m2(1, 1) = var_y;
  return p;
}
GnssHeadingSample heading(double t, double yaw, double var = 0.01) { return GnssHeadingSample{t, yaw, var}; }

TEST(GnssPosePairer, PairsAPositionWithTheHeadingOfTheSameStamp) {
  GnssPosePairer pairer;
  EXPECT_FALSE(pairer.add(heading(1.0, 0.3)));  // no position yet
  EXPECT_FALSE(pairer.add(position(1.0, 4.0, 5.0)));
  EXPECT_FALSE(pairer.add(heading(1.1, 0.3)));  // another stamp
  const auto p = pairer.add(heading(1.0 + 1e-7, 0.3));
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x_m, 4.0);
  EXPECT_DOUBLE_EQ(p->y_m, 5.0);
  EXPECT_DOUBLE_EQ(p->yaw_rad, 0.3);
  EXPECT_DOUBLE_EQ(p->sigma_xy_m, std::sqrt(0.5 * (0.04 + 0.09)));
  EXPECT_DOUBLE_EQ(p->sigma_yaw_rad, 0.1);
  EXPECT_FALSE(pairer.add(heading(1.0, 0.3)));  // the position was used
}

TEST(GnssPosePairer, FiniteOnlyIgnoresNonFiniteFixes) {
  GnssPosePairer pairer;
  EXPECT_FALSE(pairer.add(position(1.0, 4.0, 5.0), true));
  EXPECT_FALSE(pairer.add(position(2.0, std::nan(""), 5.0), true));  // ignored: the pending one stays
  EXPECT_FALSE(pairer.add(heading(1.0, std::nan("")), true));
  const auto p = pairer.add(heading(1.0, -0.2), true);
  ASSERT_TRUE(p);
  EXPECT_DOUBLE_EQ(p->x_m, 4.0);
}

TEST(StartPoseAverage, AveragesHeadingsAsUnitVectors) {
  StartPoseAverage avg;
  const double a = std::numbers::pi - 0.1;
  avg.add(position(0.0, 1.0, 2.0));
  avg.add(heading(0.0, a));
  avg.add(position(0.5, 3.0, 6.0));
  avg.add(heading(0.5, -a));  // across the +-pi seam: the mean is pi, not 0
  ASSERT_EQ(avg.count(), 2);
  EXPECT_DOUBLE_EQ(avg.span_s(), 0.5);
  const Pose2d m = avg.mean();
  EXPECT_DOUBLE_EQ(m.x, 2.0);
  EXPECT_DOUBLE_EQ(m.y, 4.0);
  EXPECT_NEAR(std::abs(m.yaw), std::numbers::pi, 1e-12);
}

/// Laps counted on a circle of radius r driven n times, in steps of `step` radians.
int laps_on_circle(double r, double turns, double step, const LapCounterOptions& o, double line_offset_m = 0.0) {
  // The car drives counter-clockwise from the bottom of the circle, heading +x; the line
  // crosses its path line_offset_m ahead of the start.
  LapCounter c(o);
  auto at = [r](double phi) { return Eigen::Vector2d(r * std::sin(phi), r - r * std::cos(phi)); };
  const double phi_line = line_offset_m / r;
  const Eigen::Vector2d lp = at(phi_line);
  c.start(Pose2d{lp.x(), lp.y(), phi_line}, at(0.0));
  int laps = 0;
  for (double phi = step; phi <= turns * 2.0 * std::numbers::pi + 1e-12; phi += step) laps += c.update(at(phi)) ? 1 : 0;
  EXPECT_EQ(laps, c.laps());
  return laps;
}

TEST(LapCounter, CountsOneLapPerTurnAndNotTheStart) {
  const LapCounterOptions o;  // 50 m before a crossing counts
  // Each turn of the 125.7 m circle crosses the line once; the last crossing is past the end
  // of 2.99 turns, at the end of 3.01.
  EXPECT_EQ(laps_on_circle(20.0, 3.01, 0.01, o), 3);
  EXPECT_EQ(laps_on_circle(20.0, 2.99, 0.01, o), 2);
  // The line 6 m ahead of the start: the start is not a crossing, each turn is.
  EXPECT_EQ(laps_on_circle(20.0, 3.0, 0.01, o, 6.0), 2);
  EXPECT_EQ(laps_on_circle(20.0, 3.0 + 6.5 / (2.0 * std::numbers::pi * 20.0), 0.01, o, 6.0), 3);
  // A lap shorter than min_lap_distance_m is no lap (a wobble on the line): with 200 m, every
  // second crossing counts.
  LapCounterOptions short_laps = o;
  short_laps.min_lap_distance_m = 200.0;
  EXPECT_EQ(laps_on_circle(20.0, 4.01, 0.01, short_laps), 2);
  EXPECT_EQ(laps_on_circle(20.0, 3.99, 0.01, short_laps), 1);
}

TEST(LapCounter, IgnoresCrossingsFarFromTheLineAndBackwards) {
  LapCounter c;
  c.start(Pose2d{0.0, 0.0, 0.0}, {-1.0, 0.0});
  c.update({-1.0, 60.0});  // 60 m of driving
  EXPECT_FALSE(c.update({1.0, 15.0}));  // crosses the line's extension 15 m from its centre
  EXPECT_FALSE(c.update({-1.0, 2.0}));  // backwards
  EXPECT_TRUE(c.update({1.0, 0.0}));   // forwards, near the centre, 50+ m since the start
  EXPECT_EQ(c.laps(), 1);
  EXPECT_DOUBLE_EQ(c.distance_since_lap_m(), 0.0);
}

TEST(Supervisor, KeepsTheFirstFaultAndWatchesProgress) {
  SupervisorOptions o;
  o.stall_timeout_s = 5.0;
  o.stall_distance_m = 1.0;
  Supervisor s(o);
  s.restart_progress({0.0, 0.0}, 0.0);
  double t = 0.0;
  for (; t < 10.0; t += 0.01)
    if (s.stalled(true, {0.5, 0.0}, t)) break;  // creeping 0.5 m: not progress
  EXPECT_NEAR(t, 5.0, 0.011);
  EXPECT_FALSE(s.stalled(true, {1.6, 0.0}, t + 0.01));  // 1.1 m from where the clock started
  EXPECT_DOUBLE_EQ(s.progress_time_s(), t + 0.01);
  EXPECT_FALSE(s.stalled(false, {1.6, 0.0}, t + 100.0));  // not driving: the clock restarts
  EXPECT_TRUE(s.raise(StackFault::no_path, "first"));
  EXPECT_FALSE(s.raise(StackFault::mpc_failed, "second"));
  EXPECT_EQ(s.fault(), StackFault::no_path);
  EXPECT_STREQ(s.fault_reason(), "first");
}

TEST(DegradedSensors, LimitsSpeedAndRampsDownWhenBothAreLost) {
  DegradedSensorOptions o;
  DegradedSensors d(o);
  d.observe(position(10.0, 0.0, 0.0));
  d.observe(GssSample{10.0, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity()});
  d.update(10.2, 24.0, 0.01, false);
  EXPECT_EQ(d.mode(), DegradedMode::none);
  EXPECT_EQ(d.speed_limit_mps(), DegradedSensors::kNoLimit);
  d.update(10.6, 24.0, 0.01, true);  // GNSS lost (0.5 s), GSS lost (0.3 s): both
  EXPECT_EQ(d.mode(), DegradedMode::gnss_and_gss_lost);
  EXPECT_DOUBLE_EQ(d.speed_limit_mps(), 24.0 - o.decel_mps2 * 0.01);  // from the car's speed
  double t = 10.6;
  for (int k = 0; k < 100; ++k) d.update(t += 0.01, 23.0, 0.01, true);
  EXPECT_NEAR(d.speed_limit_mps(), 24.0 - o.decel_mps2 * 1.01, 1e-9);  // the ramp, not the car's speed
  for (int k = 0; k < 1000; ++k) d.update(t += 0.01, 5.0, 0.01, true);
  EXPECT_DOUBLE_EQ(d.speed_limit_mps(), o.both_lost_speed_mps);
  d.observe(GssSample{t, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity()});
  d.update(t, 5.0, 0.01, true);  // GSS back, GNSS still lost, mapping lap
  EXPECT_EQ(d.mode(), DegradedMode::gnss_lost_slowed);
  EXPECT_DOUBLE_EQ(d.speed_limit_mps(), o.gnss_lost_speed_mps);
  d.update(t, 5.0, 0.01, false);  // racing: localising on the map at full speed
  EXPECT_EQ(d.mode(), DegradedMode::gnss_lost_localising);
  EXPECT_EQ(d.speed_limit_mps(), DegradedSensors::kNoLimit);
}

TEST(DegradedSensors, ScalesSlamNoiseByPhaseAndLoss) {
  DegradedSensorOptions o;
  o.gnss_lost_slam_noise_scale = 10.0;
  o.racing_slam_noise_scale = 3.0;
  o.mapping_slam_noise_scale = 2.0;
  DegradedSensors d(o);
  d.observe(position(0.0, 0.0, 0.0));
  d.observe(GssSample{0.0, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity()});
  d.update(0.1, 1.0, 0.01, true);
  EXPECT_EQ(d.slam_noise_scale(true, false, false), 3.0);  // racing with the GNSS
  EXPECT_EQ(d.slam_noise_scale(false, true, true), 2.0);   // building the map
  EXPECT_EQ(d.slam_noise_scale(false, true, false), 1.0);  // mapping on a prior
  d.update(0.4, 1.0, 0.01, true);  // GSS lost only
  EXPECT_EQ(d.slam_noise_scale(false, true, true), 2.0);
  d.observe(GssSample{0.6, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity()});
  d.update(0.7, 1.0, 0.01, true);  // GNSS lost, GSS there
  EXPECT_EQ(d.slam_noise_scale(true, false, false), 10.0);
  EXPECT_EQ(d.slam_noise_scale(false, true, true), 1.0);  // the GSS keeps the odometry
  d.update(1.0, 1.0, 0.01, true);  // both lost
  EXPECT_EQ(d.slam_noise_scale(false, true, true), 10.0);
}

TEST(SlamTimeAligner, BringsTheSlamPoseToNowWithTheEkfMotion) {
  slam::FastSlamOptions so;
  so.particles = 4;
  auto created = slam::FastSlam::create(so);
  ASSERT_TRUE(created.has_value());
  slam::FastSlam& fs = *created;
  ASSERT_TRUE(fs.reset(Pose2d{1.0, 2.0, 0.5}).ok());
  SlamTimeAligner a;
  a.start(0.0);
  estimation::VehicleEstimate then;
  then.initialized = true;
  then.x[kRbX] = 10.0;
  then.x[kRbYaw] = 0.2;
  a.record_velocity(0.0, then);
  estimation::VehicleEstimate now = then;
  // 1 m ahead and 0.5 m left in the frame of `then`, turned by 0.3 rad.
  now.x[kRbX] = 10.0 + std::cos(0.2) - 0.5 * std::sin(0.2);
  now.x[kRbY] = std::sin(0.2) + 0.5 * std::cos(0.2);
  now.x[kRbYaw] = 0.5;
  const Pose2d p = a.current_pose(fs, now);
  EXPECT_NEAR(p.x, 1.0 + std::cos(0.5) - 0.5 * std::sin(0.5), 1e-12);
  EXPECT_NEAR(p.y, 2.0 + std::sin(0.5) + 0.5 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(p.yaw, 0.8, 1e-12);
  // A frame older than the filter, or without a finite time, is not used.
  a.record_velocity(0.1, now);
  const ConeFrame late{-0.1, {}};
  EXPECT_FALSE(a.update(fs, late));
  const ConeFrame nan_time{std::nan(""), {}};
  EXPECT_FALSE(a.update(fs, nan_time));
  const ConeFrame ok{0.05, {}};
  EXPECT_TRUE(a.update(fs, ok));
  EXPECT_DOUBLE_EQ(a.filter_time_s(), 0.05);
}

// Each part refuses impossible options by itself, naming the field, instead of running on
// them (they were never checked outside AutonomousSystemOptions).
TEST(StackParts, CreateRefusesImpossibleOptionsNamingTheField) {
  const auto named = [](const Status& s, const char* field) {
    return s.code() == StatusCode::invalid_argument && s.message().find(field) != std::string::npos;
  };
  SupervisorOptions so;
  so.stall_distance_m = -1.0;
  const auto supervisor = Supervisor::create(so);
  ASSERT_FALSE(supervisor);
  EXPECT_TRUE(named(supervisor.error(), "stall_distance_m")) << supervisor.error().message();
  LapCounterOptions lo;
  lo.min_lap_distance_m = NAN;
  const auto laps = LapCounter::create(lo);
  ASSERT_FALSE(laps);
  EXPECT_TRUE(named(laps.error(), "min_lap_distance_m")) << laps.error().message();
  DegradedSensorOptions dso;
  dso.gss_lost_after_s = -0.1;
  const auto degraded = DegradedSensors::create(dso);
  ASSERT_FALSE(degraded);
  EXPECT_TRUE(named(degraded.error(), "gss_lost_after_s")) << degraded.error().message();
  RacingMpcOptions ro;
  ro.restart_below_mps = 0.0;
  const auto racing = RacingMpc::create(ro);
  ASSERT_FALSE(racing);
  EXPECT_TRUE(named(racing.error(), "restart_below_mps")) << racing.error().message();
  MissionPathOptions po;
  po.start_average_s = 0.0;
  const auto paths = MissionPathRunner::create(mission_spec(MissionKind::acceleration), po);
  ASSERT_FALSE(paths);
  EXPECT_TRUE(named(paths.error(), "start_average_s")) << paths.error().message();
  EXPECT_TRUE(Supervisor::create({}) && LapCounter::create({}) && DegradedSensors::create({}) &&
              RacingMpc::create({}) && MissionPathRunner::create(mission_spec(MissionKind::skidpad), {}));
}

TEST(MissionPathRunner, CountsTheAccelerationRunAndAsksToStopPastTheFinish) {
  const MissionSpec spec = mission_spec(MissionKind::acceleration);
  MissionPathOptions o;
  MissionPathRunner r(spec, o);
  ASSERT_TRUE(r.start(Pose2d{5.0, -2.0, 0.0}).ok());
  // The car starts start_offset_m behind the start line; the finish is 75 m after it.
  const double start_line = 5.0 + o.acceleration.start_offset_m;
  MissionPathRunner::Update u = r.update(0.0, Pose2d{5.0, -2.0, 0.0}, 0.0, true);
  EXPECT_EQ(u.laps, 0);
  EXPECT_EQ(u.request, MissionRequest::race);
  double x = 5.0;
  for (; x < start_line + 80.0; x += 0.5) {
    u = r.update(1.0, Pose2d{x, -2.0, 0.0}, 20.0, false);
    if (u.request != MissionRequest::race) break;
  }
  EXPECT_EQ(u.request, MissionRequest::stop);
  EXPECT_EQ(u.laps, 1);
  EXPECT_GE(x - start_line, spec.finish_distance_m);
  EXPECT_LT(x - start_line, spec.finish_distance_m + 0.5 + 1e-9);
  // The decision is reported once.
  EXPECT_EQ(r.update(1.1, Pose2d{x + 0.5, -2.0, 0.0}, 19.0, false).request, MissionRequest::race);
}

// The racing MPC's last line of defence: a car held at a standstill while racing, without
// progress for restart_after_s, gets a cold-started solver — once per restart_after_s, never
// when not racing, never while it moves. The car here stands still on a circle.
TEST(RacingMpc, ColdStartsAStandstillWithoutProgressOncePerPeriod) {
  std::vector<Eigen::Vector2d> circle;
  for (int k = 0; k < 60; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 60.0;
    circle.emplace_back(20.0 * std::cos(a), 20.0 * std::sin(a));
  }
  const auto path = planning::CenterlineSpline::fit(circle, true).value();
  RacingMpcOptions ro;
  ro.restart_after_s = 1.0;
  RacingMpc mpc(ro);
  const control::MpcOptions mo;
  ASSERT_TRUE(mpc.start(VehicleParams{}, mo, path).ok());
  estimation::VehicleEstimate e;
  e.initialized = true;
  RacingMpc::Inputs in;
  in.estimate = &e;
  in.pose = Pose2d{20.0, 0.0, 0.5 * std::numbers::pi};
  in.racing = true;
  in.progress_time_s = 0.0;
  const double dt = mo.dt_s;
  int steps = 0;  // the time is steps * dt: no drift from summing dt
  auto run_until = [&](double t_end) {
    for (; steps * dt < t_end - 1e-9; ++steps) {
      in.t_s = steps * dt;
      (void)mpc.step(in);
    }
    in.t_s = steps * dt;
  };
  run_until(0.999);  // standing, but not yet restart_after_s without progress
  EXPECT_EQ(mpc.restarts(), 0);
  run_until(1.0 + 0.5 * dt);
  EXPECT_EQ(mpc.restarts(), 1);
  run_until(1.999);  // the next one is due restart_after_s after the last
  EXPECT_EQ(mpc.restarts(), 1);
  run_until(3.0 + 0.5 * dt);
  EXPECT_EQ(mpc.restarts(), 3);
  in.racing = false;  // stopping or not racing: the standstill is wanted
  run_until(6.0);
  EXPECT_EQ(mpc.restarts(), 3);
  in.racing = true;
  e.x[kRbVx] = 2.0 * ro.restart_below_mps;  // moving: no restart however long ago the progress
  run_until(9.0);
  EXPECT_EQ(mpc.restarts(), 3);
  e.x[kRbVx] = 0.0;
  in.progress_time_s = in.t_s;  // progress just now: the clock starts again
  const double since = in.t_s;
  run_until(since + 0.95);
  EXPECT_EQ(mpc.restarts(), 3);
  run_until(since + 1.0 + 0.5 * dt);
  EXPECT_EQ(mpc.restarts(), 4);
  EXPECT_GT(steps, 0);
}

TEST(RacingMpc, NeverRestartsWhenTheRestartIsOff) {
  std::vector<Eigen::Vector2d> line;
  for (int k = 0; k < 30; ++k) line.emplace_back(2.0 * k, 0.0);
  const auto path = planning::CenterlineSpline::fit(line, false).value();
  RacingMpcOptions ro;
  ro.restart_after_s = 0.0;
  RacingMpc mpc(ro);
  ASSERT_TRUE(mpc.start(VehicleParams{}, control::MpcOptions{}, path).ok());
  estimation::VehicleEstimate e;
  e.initialized = true;
  RacingMpc::Inputs in;
  in.estimate = &e;
  in.pose = Pose2d{2.0, 0.0, 0.0};
  in.racing = true;
  for (; in.t_s < 5.0; in.t_s += 0.01) (void)mpc.step(in);
  EXPECT_EQ(mpc.restarts(), 0);
}

}  // namespace
}  // namespace fsd::mission
