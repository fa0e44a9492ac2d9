// SPDX-License-Identifier: MIT
// Issue 35's stall class: the full stack's racing MPC must not hold the car at a standstill
// in a hairpin after a long straight. Paperclip layouts (two straights joined by two
// hairpins) over the rules' ranges: straights 40-80 m, hairpins from the minimum 9 m
// outside diameter, lanes 3-5 m, both driving directions. The cold restart, the last line
// of defence, is switched off: a stall is then a "no progress" stop, so every run must
// finish its laps with no restart, no stack fault, no cone down and the racing laps inside
// the new-venue bound. Two 80 m layouts still hit cones in lap 2, the lap the MPC takes
// over in (docs/sim-tracks.md); they are asserted as known failures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "fsd/closed_loop/stack_driver.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim.hpp"
#include "fsd/sim/paperclip_layout.hpp"
#include "sanitizer_build.hpp"

namespace fsd::mission {
namespace {

constexpr int kLaps = testing::full_or_sanitized(4, 2);

struct Paperclip {
  double straight_m, lane_m, diameter_m;
  bool clockwise;
  /// Known and open (docs/sim-tracks.md): cones hit in lap 2, the lap after the MPC takes
  /// over. The test asserts the hits, so that it says when they are gone.
  bool known_lap2_hits = false;
};

void drive_paperclip(const Paperclip& p) {
  sim::PaperclipOptions po;
  po.straight_m = p.straight_m;
  po.lane_width_m = p.lane_m;
  po.hairpin_outside_diameter_m = p.diameter_m;
  po.clockwise = p.clockwise;
  auto track = sim::paperclip_layout(po);
  ASSERT_TRUE(track) << track.error().message();
  sim::RunOptions opt;
  opt.laps = kLaps;
  opt.seed = 1;
  auto sc = sim::make_scenario(*track, sim::Discipline::trackdrive, opt.vehicle);
  ASSERT_TRUE(sc) << sc.error().message();
  AutonomousSystemOptions o;
  o.mission.laps = opt.laps;
  o.racing.restart_after_s = 0.0;  // never: a stall must show as a stop, not be recovered from
  auto driver = closed_loop::StackDriver::create(o, opt.sensors);
  ASSERT_TRUE(driver) << driver.error().message();
  const sim::RunResult r = sim::run(*sc, *driver, opt);
  char name[96];
  std::snprintf(name, sizeof name, "paperclip %.0f m, lane %.1f m, hairpin %.1f m, %s", p.straight_m, p.lane_m,
                p.diameter_m, p.clockwise ? "clockwise" : "counter-clockwise");
  double worst = 0.0;
  for (std::size_t k = 1; k < r.laps.size(); ++k) worst = std::max(worst, r.laps[k].ratio);
  std::printf("  %s: %s, laps %zu, worst racing lap %.3f x, DOO %d, off-course %d, stack %s (%s)\n", name,
              r.finished ? "finished" : r.dnf_reason.c_str(), r.laps.size(), worst, r.doo_total, r.off_course_total,
              std::string(to_string(driver->last().fault)).c_str(), driver->last().reason);
  for (std::size_t k = 0; k < r.laps.size(); ++k)
    std::printf("    lap %zu: %.3f x, DOO %d, off-course %d\n", k + 1, r.laps[k].ratio, r.laps[k].doo, r.laps[k].off_course);
  EXPECT_TRUE(r.finished) << name << ": " << r.dnf_reason;
  EXPECT_EQ(static_cast<int>(r.laps.size()), opt.laps) << name;
  EXPECT_EQ(driver->last().fault, StackFault::none) << name << ": " << driver->last().reason;
  EXPECT_EQ(driver->stack().mpc_restarts(), 0) << name;
  EXPECT_EQ(r.off_course_total, 0) << name;
  for (std::size_t k = 0; k < r.laps.size(); ++k) {
    if (k == 1 && p.known_lap2_hits) {
      if (!testing::kSanitizerBuild) {
        EXPECT_GT(r.laps[k].doo, 0) << name << " lap 2 is clean now: take it off the known failures";
      }
      continue;
    }
    EXPECT_EQ(r.laps[k].doo, 0) << name << " lap " << k + 1;
    // A stall of a second in a racing lap would push it past the new-venue bound.
    if (k > 0) {
      EXPECT_LE(r.laps[k].ratio, 1.15) << name << " lap " << k + 1;
    }
  }
}

class HairpinsAfterStraights : public ::testing::TestWithParam<Paperclip> {};

TEST_P(HairpinsAfterStraights, RacingMpcNeverStallsWithoutTheColdRestart) { drive_paperclip(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    RulesRanges, HairpinsAfterStraights,
    ::testing::Values(Paperclip{40.0, 3.0, 9.0, false}, Paperclip{80.0, 3.0, 9.0, false, true},
                      Paperclip{80.0, 3.0, 9.0, true}, Paperclip{60.0, 4.0, 10.0, true},
                      Paperclip{80.0, 3.5, 9.0, false, true}, Paperclip{70.0, 5.0, 12.0, false}),
    [](const ::testing::TestParamInfo<Paperclip>& i) {
      const Paperclip& p = i.param;
      return "straight" + std::to_string(static_cast<int>(p.straight_m)) + "_lane" +
             std::to_string(static_cast<int>(10 * p.lane_m)) + "dm_hairpin" +
             std::to_string(static_cast<int>(10 * p.diameter_m)) + "dm_" + (p.clockwise ? "cw" : "ccw");
    });

}  // namespace
}  // namespace fsd::mission
