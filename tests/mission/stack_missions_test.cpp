// SPDX-License-Identifier: MIT
// AutonomousSystem on the non-lap missions (issue 8): Acceleration (lane 3, 4, 5 m) and
// Skidpad in closed loop in fsd::sim on the simulated sensors, the EBS test on the
// acceleration layout, Inspection at the library level (the car does not drive; the
// simulator has no such discipline). Truth: the simulator's timing, QSS bounds, cone
// contacts, track limits, exit-lane check and skidpad scorer, and the true vehicle
// state for the EBS stopping distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <span>
#include <vector>

#include "counted_step.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim.hpp"
#include "sanitizer_build.hpp"
#include "fsd/closed_loop/stack_driver.hpp"

namespace fsd::mission {
namespace {

/// StackDriver's glue, counting the allocations of the stack's step() (all but the
/// set-up step, where the mission path and the MPC are built) and recording the truth.
class ProbeDriver {
 public:
  explicit ProbeDriver(closed_loop::StackDriver& d) : driver_(d) {}
  sim::VehicleCommand step(const sim::DriverInput& in) {
    const sim::VehicleCommand c = driver_.step(in, [this](AutonomousSystem& s, const StackInput& x) {
      const StackPhase before = s.phase();
      std::size_t n = 0;
      StackOutput out = counted_step(s, x, n);
      const bool set_up = before == StackPhase::waiting && out.phase != StackPhase::waiting;
      (set_up ? set_up_allocations : allocations) += n;
      if (phases.empty() || phases.back() != s.mission_phase()) phases.push_back(s.mission_phase());
      return out;
    });
    const StackOutput& out = driver_.last();
    const Eigen::Vector2d p = in.truth.pose.translation();
    max_speed_mps = std::max(max_speed_mps, in.truth.velocity_mps.x());
    if (out.as.state == AsState::emergency && trigger_speed_mps < 0.0) {
      trigger_speed_mps = in.truth.velocity_mps.x();
      trigger_position = p;
    }
    last_speed_mps = in.truth.velocity_mps.x();
    last_position = p;
    return c;
  }
  void request_stop() { driver_.request_stop(); }

  std::size_t allocations = 0, set_up_allocations = 0;
  std::vector<planning::MissionPhase> phases;
  double max_speed_mps = 0.0, trigger_speed_mps = -1.0, last_speed_mps = 0.0;
  Eigen::Vector2d trigger_position = Eigen::Vector2d::Zero(), last_position = Eigen::Vector2d::Zero();

 private:
  closed_loop::StackDriver& driver_;
};

struct MissionRun {
  sim::RunResult run;
  StackOutput last;
  ProbeDriver* probe = nullptr;
};

template <typename Check>
void drive(const Track& track, sim::Discipline d, MissionKind kind, sim::RunOptions opt, Check&& check,
           const sim::ScenarioOptions& scenario = {}) {
  auto sc = sim::make_scenario(track, d, opt.vehicle, scenario);
  ASSERT_TRUE(sc) << sc.error().message();
  AutonomousSystemOptions o;
  o.mission = mission_spec(kind);
  if (kind == MissionKind::trackdrive) o.mission.laps = opt.laps;
  o.vehicle = opt.vehicle;
  auto driver = closed_loop::StackDriver::create(o, opt.sensors);
  ASSERT_TRUE(driver) << driver.error().message();
  ProbeDriver probe(*driver);
  MissionRun r;
  r.run = sim::run(*sc, probe, opt);
  r.last = driver->last();
  r.probe = &probe;
  std::printf("  %s on %s: %s, laps %zu, ratios", std::string(to_string(kind)).c_str(), track.name.c_str(),
              r.run.finished ? "finished" : r.run.dnf_reason.c_str(), r.run.laps.size());
  for (const auto& l : r.run.laps) std::printf(" %.3f", l.ratio);
  std::printf(", DOO %d, off-course %d, max |e| %.2f m, max v %.2f m/s, stack: %s / %s (%s)\n", r.run.doo_total,
              r.run.off_course_total, r.run.max_lateral_error_m, probe.max_speed_mps,
              std::string(to_string(r.last.phase)).c_str(), std::string(to_string(r.last.fault)).c_str(),
              r.last.reason);
  const auto truth = sim::world_cones(sc->track);
  for (std::size_t i : r.run.hit_cones)  // where a hit cone stood, to tell the boundary from a placed one
    std::printf("    hit cone %zu: %s at (%.2f, %.2f)\n", i, std::string(to_string(truth[i].color)).c_str(),
                truth[i].position.x(), truth[i].position.y());
  check(r);
}

// Acceleration, lane 3, 4 and 5 m (the stack does not know the width: the path is hard-
// coded, the MPC keeps to a 3 m lane): within 1.15 x the standing-start QSS bound (power
// and friction limited), 0 DOO, stopped inside the exit lane; no allocation after set-up.
// The 3 m lane (the tightest) with sensor seeds 1-4: the path's placement depends on the
// GNSS heading noise.
TEST(StackMissions, AccelerationLaneWidths3To5) {
  struct Case {
    double width_m;
    std::uint64_t seed;
  };
  const std::vector<Case> cases{{3.0, 1}, {4.0, 1}, {5.0, 1}, {3.0, 2}, {3.0, 3}, {3.0, 4}};
  const std::size_t n = static_cast<std::size_t>(testing::full_or_sanitized(static_cast<int>(cases.size()), 1));
  for (std::size_t k = 0; k < n; ++k) {
    sim::AccelerationLayoutOptions lo;
    lo.lane_width_m = cases[k].width_m;
    auto track = sim::acceleration_layout(lo);
    ASSERT_TRUE(track) << track.error().message();
    track->name = "acceleration-" + std::to_string(static_cast<int>(cases[k].width_m)) + "m-seed" +
                  std::to_string(cases[k].seed);
    sim::RunOptions opt;
    opt.seed = cases[k].seed;
    drive(*track, sim::Discipline::acceleration, MissionKind::acceleration, opt, [&](const MissionRun& r) {
      const std::string name = track->name;
      EXPECT_TRUE(r.run.finished) << name << ": " << r.run.dnf_reason;
      EXPECT_TRUE(r.run.stopped_in_exit_lane) << name;
      ASSERT_EQ(r.run.laps.size(), 1u) << name;
      EXPECT_LE(r.run.laps[0].ratio, 1.15) << name;
      EXPECT_EQ(r.run.doo_total, 0) << name;
      EXPECT_EQ(r.run.off_course_total, 0) << name;
      EXPECT_EQ(r.last.fault, StackFault::none) << name << ": " << r.last.reason;
      EXPECT_EQ(r.last.laps, 1) << name;
      EXPECT_EQ(r.probe->allocations, 0u) << name;
      EXPECT_GT(r.probe->set_up_allocations, 0u) << name;  // the path and the MPC, once
      EXPECT_TRUE(r.last.phase == StackPhase::stopping || r.last.phase == StackPhase::stopped) << name;
    });
  }
}

// Skidpad: the simulator's scorer checks the sequence (right x2, left x2 by the heading
// turned between crossings), the stack's sequencer goes through the phases in order; the
// timed laps (2nd right, 2nd left) within 1.25 x the QSS bound of the lateral limit.
TEST(StackMissions, SkidpadSequenceAndTimedLaps) {
  auto track = sim::skidpad_layout();
  ASSERT_TRUE(track) << track.error().message();
  track->name = "skidpad";
  drive(*track, sim::Discipline::skidpad, MissionKind::skidpad, sim::RunOptions{}, [&](const MissionRun& r) {
    EXPECT_TRUE(r.run.finished) << r.run.dnf_reason;
    EXPECT_TRUE(r.run.skidpad.sequence_ok) << r.run.skidpad.error;
    EXPECT_TRUE(r.run.stopped_in_exit_lane);
    ASSERT_EQ(r.run.laps.size(), 4u);
    EXPECT_LE(r.run.laps[1].ratio, 1.25);
    EXPECT_LE(r.run.laps[3].ratio, 1.25);
    EXPECT_EQ(r.run.doo_total, 0);
    EXPECT_EQ(r.run.off_course_total, 0);
    EXPECT_EQ(r.last.fault, StackFault::none) << r.last.reason;
    EXPECT_EQ(r.last.laps, 4);
    EXPECT_EQ(r.probe->allocations, 0u);
    using P = planning::MissionPhase;
    const std::vector<P> expected{P::finished /* before the start */, P::entry,      P::right_lap_1, P::right_lap_2,
                                  P::left_lap_1,                      P::left_lap_2, P::exit};
    EXPECT_EQ(r.probe->phases, expected);
  });
}

// EBS test on the acceleration layout: the MPC accelerates on the hard-coded straight,
// at 40 km/h (the EKF's speed) the stack triggers the EBS: AS Emergency, full brake, the
// car stops. The simulator's run then ends as "stopped on track" (it scores acceleration,
// not the EBS test); the figures come from the true state.
TEST(StackMissions, EbsTestTriggersAtTheTestSpeedAndStops) {
  auto track = sim::acceleration_layout();
  ASSERT_TRUE(track);
  track->name = "acceleration";
  sim::RunOptions opt;
  opt.stuck_time_s = 1.0;
  const double v_test = mission_spec(MissionKind::ebs_test).ebs_test_speed_mps;
  drive(*track, sim::Discipline::acceleration, MissionKind::ebs_test, opt, [&](const MissionRun& r) {
    const ProbeDriver& p = *r.probe;
    ASSERT_GT(p.trigger_speed_mps, 0.0) << "the EBS was never triggered";
    EXPECT_EQ(r.last.as.state, AsState::emergency);
    EXPECT_TRUE(r.last.as.trigger_ebs);
    EXPECT_EQ(r.last.phase, StackPhase::stopped) << r.last.reason;
    EXPECT_EQ(r.last.fault, StackFault::none) << r.last.reason;
    EXPECT_NEAR(p.trigger_speed_mps, v_test, 0.5);  // the true speed when the EBS fired
    EXPECT_LT(p.max_speed_mps, v_test + 1.0);
    EXPECT_LT(std::abs(p.last_speed_mps), 0.05);  // at rest
    const double d = (p.last_position - p.trigger_position).norm();
    // Closed form with the full brake force and no delay: v^2 / (2 F / m).
    const double a = opt.vehicle.max_brake_force_N / opt.vehicle.mass_kg;
    const double d_ideal = p.trigger_speed_mps * p.trigger_speed_mps / (2.0 * a);
    std::printf("  EBS test: triggered at %.2f m/s (true), stopping distance %.2f m (ideal full brake %.2f m)\n",
                p.trigger_speed_mps, d, d_ideal);
    EXPECT_GE(d, 0.9 * d_ideal);
    EXPECT_LE(d, 1.5 * d_ideal + 1.0);
    EXPECT_EQ(r.run.doo_total, 0);
    EXPECT_EQ(r.run.off_course_total, 0);
    EXPECT_EQ(p.allocations, 0u);
  });
}

AsInputs ready(bool go) {
  AsInputs a;
  a.asms_on = a.ebs_armed = a.mission_selected = true;
  a.go = go;
  return a;
}

// Inspection at the library level (the car on jacks, at rest: GNSS pose, zero GSS and
// IMU samples): no path, no driving; from may_move on a steering sine sweep and the spin
// force for duration_s, then braking and AS Finished. step() allocates nothing.
TEST(StackMissions, InspectionSweepsSteeringSpinsAndFinishes) {
  AutonomousSystemOptions o;
  o.mission = mission_spec(MissionKind::inspection);
  auto s = AutonomousSystem::create(o);
  ASSERT_TRUE(s) << s.error().message();
  const double amp = o.inspection.steer_fraction * o.vehicle.max_steer_rad;
  const double w = 2.0 * pi_v<double> / o.inspection.sweep_period_s;
  const double t_move = 8.0;  // Go at 5 s (after the 5 s in Ready), may move 3 s later
  double steer_min = 0.0, steer_max = 0.0, t_finished = -1.0, max_sweep_error = 0.0;
  std::size_t allocations = 0, spinning_steps = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double t = 0.01 * k;
    std::vector<estimation::SensorSample> samples;
    samples.push_back(estimation::GssSample{t, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity() * 1e-4});
    samples.push_back(estimation::ImuYawRateSample{t, 0.0, 1e-6});
    samples.push_back(estimation::ImuAccelSample{t, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity() * 1e-2});
    if (k % 10 == 0) {
      samples.push_back(estimation::GnssPositionSample{t, Eigen::Vector2d(3.0, -2.0), Eigen::Matrix2d::Identity() * 4e-4});
      samples.push_back(estimation::GnssHeadingSample{t, 0.4, 1e-5});
    }
    StackInput in;
    in.t_s = t;
    in.as = ready(t >= 5.0);
    in.samples = samples;
    StackOutput out;
    {
      testing::AllocationCounter counter;
      out = s->step(in);
      allocations += counter.count();
    }
    ASSERT_EQ(out.fault, StackFault::none) << "t " << t << ": " << out.reason;
    if (t < t_move - 1e-9) {
      EXPECT_LE(out.force_N, 0.0) << t;
      continue;
    }
    const double ti = t - t_move;
    if (ti < o.mission.duration_s - 0.02) {
      EXPECT_EQ(out.phase, StackPhase::inspecting) << t;
      EXPECT_DOUBLE_EQ(out.force_N, o.inspection.spin_force_N) << t;
      max_sweep_error = std::max(max_sweep_error, std::abs(out.steer_rad - amp * std::sin(w * ti)));
      steer_min = std::min(steer_min, out.steer_rad);
      steer_max = std::max(steer_max, out.steer_rad);
      ++spinning_steps;
    } else if (ti > o.mission.duration_s + 0.02) {
      EXPECT_LE(out.force_N, 0.0) << t;
      EXPECT_NE(out.as.state, AsState::emergency) << t;
      if (out.as.state == AsState::finished && t_finished < 0.0) t_finished = t;
    }
  }
  EXPECT_LT(max_sweep_error, 1e-9);
  EXPECT_NEAR(steer_min, -amp, 1e-3);
  EXPECT_NEAR(steer_max, amp, 1e-3);
  EXPECT_GT(spinning_steps, 2400u);
  ASSERT_GT(t_finished, 0.0) << "AS Finished never reached";
  EXPECT_NEAR(t_finished, t_move + o.mission.duration_s, 0.05);
  EXPECT_EQ(allocations, 0u);
}

// Bad mission options are refused at create() with the reason.
// Sensor faults in trackdrive on FSG19 (4 laps; lap 1 maps, laps 2-4 race on the frozen
// map). GNSS outage 50-70 s (racing laps 3-4) and in the mapping lap (10-25 s), GSS
// outage 50-70 s, ~14 % false-positive cones (1.5 per frame of ~11) and 30 % colour
// confusion: every one finishes with no cone hit, the racing laps within 1.25 x the QSS
// bound and lap 1 within 1.6 x. The GNSS outage in racing is what
// AutonomousSystemOptions::gnss_lost_slam_noise_scale (10) is for: at 1 the pose drifted
// 2-3 m and the car hit 9 cones (docs/missions.md). GNSS and GSS lost together: the stack
// slows to both_lost_speed_mps (the lap with the outage is the slowed one), no cone hit.
TEST(StackMissions, SensorFaultsFinishWithoutHittingCones) {
  struct Case {
    const char* name;
    void (*apply)(sim::SensorSuiteOptions&);
    std::size_t slowed_lap = 0;  ///< 1-based lap the stack slows down in (0: none)
  };
  const Case cases[] = {
      {"GNSS outage 50-70 s (racing)", [](sim::SensorSuiteOptions& s) { s.gnss.schedule.outages.push_back({50.0, 70.0}); }},
      // From the stack's tuning of 2026-12-15 (curve braking in lap 1, MPC lane 0.35 m) to
      // the MPC's tracking cold-start guess (2026-12-22) this hit one cone at 16 m/s in
      // racing lap 2, the take-over lap (docs/missions.md).
      {"GNSS outage 10-25 s (mapping)", [](sim::SensorSuiteOptions& s) { s.gnss.schedule.outages.push_back({10.0, 25.0}); }},
      {"GSS outage 50-70 s", [](sim::SensorSuiteOptions& s) { s.gss.schedule.outages.push_back({50.0, 70.0}); }},
      {"1.5 false positives per frame", [](sim::SensorSuiteOptions& s) { s.cones.false_positive_mean_per_frame = 1.5; }},
      {"30 % colour confusion", [](sim::SensorSuiteOptions& s) { s.cones.color_confusion_probability = 0.3; }},
      // GNSS and GSS gone: 5 m/s, reached at degraded_decel_mps2, until they return.
      {"GNSS + GSS outage 50-70 s (racing)",
       [](sim::SensorSuiteOptions& s) {
         s.gnss.schedule.outages.push_back({50.0, 70.0});
         s.gss.schedule.outages.push_back({50.0, 70.0});
       },
       3},
      {"GNSS + GSS outage 10-25 s (mapping)",
       [](sim::SensorSuiteOptions& s) {
         s.gnss.schedule.outages.push_back({10.0, 25.0});
         s.gss.schedule.outages.push_back({10.0, 25.0});
       },
       1},
  };
  const Track fsg = *io::builtin_track("FSG19");
  // Under the sanitizer only the first (the same code paths; figures: the release suite).
  const int n = fsd::testing::full_or_sanitized(static_cast<int>(std::size(cases)), 1);
  for (const Case& c : std::span(cases, static_cast<std::size_t>(n))) {
    SCOPED_TRACE(c.name);
    std::printf("  %s:\n", c.name);
    sim::RunOptions opt;
    opt.laps = 4;
    c.apply(opt.sensors);
    drive(fsg, sim::Discipline::trackdrive, MissionKind::trackdrive, opt, [&](const MissionRun& r) {
      EXPECT_TRUE(r.run.finished) << r.run.dnf_reason;
      EXPECT_EQ(r.run.doo_total, 0);
      EXPECT_EQ(r.run.off_course_total, 0);
      ASSERT_EQ(r.run.laps.size(), 4u);
      for (std::size_t i = 0; i < r.run.laps.size(); ++i) {
        const double ratio = r.run.laps[i].ratio;
        if (i + 1 == c.slowed_lap) {
          EXPECT_GT(ratio, i == 0 ? 1.6 : 1.25) << "lap " << i + 1 << " should be slowed down";
          EXPECT_LE(ratio, 2.0) << "lap " << i + 1;
        } else {
          EXPECT_LE(ratio, i == 0 ? 1.6 : 1.25) << "lap " << i + 1;
        }
      }
      EXPECT_EQ(r.last.fault, StackFault::none);
    });
  }
}

TEST(StackMissions, ImpossibleMissionOptionsAreRefusedWithTheReason) {
  AutonomousSystemOptions o;
  o.mission = mission_spec(MissionKind::skidpad);
  o.paths.skidpad.laps_per_side = 3;
  auto s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("laps_per_side"), std::string::npos) << s.error().message();
  o = AutonomousSystemOptions{};
  o.mission = mission_spec(MissionKind::acceleration);
  o.mission.finish_distance_m = 500.0;
  s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("finish_distance_m"), std::string::npos) << s.error().message();
  o = AutonomousSystemOptions{};
  o.mission = mission_spec(MissionKind::inspection);
  o.inspection.spin_force_N = -1.0;
  s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("inspection.spin_force_N"), std::string::npos) << s.error().message();
  o = AutonomousSystemOptions{};
  o.mission = mission_spec(MissionKind::trackdrive);
  o.mission.stop = StopRule::after_duration;
  o.mission.duration_s = 10.0;
  s = AutonomousSystem::create(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message().find("last lap"), std::string::npos) << s.error().message();
}

}  // namespace
}  // namespace fsd::mission
