// SPDX-License-Identifier: MIT
// The generalisation suite in CI: the first 30 layouts of sim::generalisation_suite()
// (every track family), trackdrive 10 laps with the full stack at sensor seed 1, held to
// the bounds a new venue asks for: finished, no cone down or out, never off course, the
// mapping lap within 1.6 x and the racing laps within 1.15 x the centerline QSS bound,
// and no cold restart of the MPC (a stall is a failure, not something to recover from).
// All 200 layouts x sensor seeds 1-3 run as a campaign (docs/missions.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim.hpp"
#include "sanitizer_build.hpp"
#include "fsd/closed_loop/stack_driver.hpp"

namespace fsd::mission {
namespace {

class GeneralisationSuite : public ::testing::TestWithParam<int> {};

TEST_P(GeneralisationSuite, TrackdriveMeetsTheNewVenueBounds) {
  const sim::SuiteLayout layout = sim::generalisation_suite()[static_cast<std::size_t>(GetParam())];
  auto track = sim::generate_family_track(layout.family, layout.seed);
  ASSERT_TRUE(track) << layout.track_argument() << ": " << track.error().message();
  sim::RunOptions opt;
  opt.laps = testing::full_or_sanitized(10, 2);
  opt.seed = 1;
  auto sc = sim::make_scenario(*track, sim::Discipline::trackdrive, opt.vehicle);
  ASSERT_TRUE(sc) << sc.error().message();
  AutonomousSystemOptions o;
  o.mission.laps = opt.laps;
  auto driver = closed_loop::StackDriver::create(o, opt.sensors);
  ASSERT_TRUE(driver) << driver.error().message();
  const sim::RunResult r = sim::run(*sc, *driver, opt);
  const std::string name = layout.track_argument();
  std::printf("  %s: %s, laps %zu, lap 1 %.3f x, DOO %d, off-course %d, restarts %d, stack %s (%s)\n", name.c_str(),
              r.finished ? "finished" : r.dnf_reason.c_str(), r.laps.size(), r.laps.empty() ? 0.0 : r.laps[0].ratio,
              r.doo_total, r.off_course_total, driver->stack().mpc_restarts(),
              std::string(to_string(driver->last().fault)).c_str(), driver->last().reason);
  EXPECT_TRUE(r.finished) << name << ": " << r.dnf_reason;
  ASSERT_EQ(static_cast<int>(r.laps.size()), opt.laps) << name;
  EXPECT_EQ(r.doo_total, 0) << name;
  EXPECT_EQ(r.off_course_total, 0) << name;
  // Known, open (docs/sim-tracks.md): on hairpins:1001's long straights the mapping lap
  // can only go as fast as it can stop within its mapped path, which leaves the first lap
  // just above the bound. The test fails when that changes.
  if (name == "generated:hairpins:1001" && !testing::kSanitizerBuild)
    EXPECT_GT(r.laps[0].ratio, 1.6) << name << " now meets the lap 1 bound: take it off the known failures";
  else
    EXPECT_LE(r.laps[0].ratio, 1.6) << name;
  for (std::size_t k = 1; k < r.laps.size(); ++k) EXPECT_LE(r.laps[k].ratio, 1.15) << name << " lap " << k + 1;
  EXPECT_EQ(driver->stack().mpc_restarts(), 0) << name;
  EXPECT_EQ(driver->last().fault, StackFault::none) << name << ": " << driver->last().reason;
}

INSTANTIATE_TEST_SUITE_P(First30, GeneralisationSuite,
                         ::testing::Range(0, testing::full_or_sanitized(30, 4)),
                         [](const ::testing::TestParamInfo<int>& i) {
                           const auto l = sim::generalisation_suite()[static_cast<std::size_t>(i.param)];
                           return std::string(sim::to_string(l.family)) + "_" + std::to_string(l.seed);
                         });

}  // namespace
}  // namespace fsd::mission
