// SPDX-License-Identifier: MIT
// Cones that are not the track: venue cones lying outside the lane (class unknown in the
// layout files) are mapped, but never planned with.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "alloc_counter.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "fsd/mission/track_cones.hpp"
#include "fsd/sim.hpp"
#include "sanitizer_build.hpp"
#include "fsd/closed_loop/stack_driver.hpp"

namespace fsd::mission {
namespace {

Coned cone(double x, ConeColor label, std::initializer_list<ConeColor> sightings) {
  Coned c;
  c.position = {x, 0.0};
  c.color = label;
  for (ConeColor s : sightings)
    if (s != ConeColor::unknown) c.belief.add(s);
  return c;
}

TEST(TrackCones, AMapConeWithoutAnyColourEvidenceIsNotPlannedWith) {
  std::vector<Coned> map{cone(0, ConeColor::blue, {ConeColor::blue, ConeColor::unknown}),
                         cone(1, ConeColor::unknown, {ConeColor::unknown, ConeColor::unknown, ConeColor::unknown}),
                         cone(2, ConeColor::yellow, {}),  // a known class without sightings (a prior map)
                         cone(3, ConeColor::unknown, {ConeColor::orange_big}),
                         cone(4, ConeColor::unknown, {})};
  map.reserve(16);
  testing::AllocationCounter count;
  drop_unrecognised_cones(map);
  EXPECT_EQ(count.count(), 0u);
  ASSERT_EQ(map.size(), 3u);
  EXPECT_EQ(map[0].position.x(), 0.0);
  EXPECT_EQ(map[1].position.x(), 2.0);
  EXPECT_EQ(map[2].position.x(), 3.0);
}

// A layout of the mixed family whose stray cones lie beyond the outer boundary of a corner,
// where they continue the lane straight on: planning with them, the mapping lap left the
// track there (8 m from the centerline in lap 1).
TEST(TrackCones, StrayConesBeyondACornerDoNotLeadTheCarOffTheTrack) {
  auto track = sim::generate_family_track(sim::TrackFamily::mixed, 1009);
  ASSERT_TRUE(track);
  ASSERT_GT(track->count(ConeColor::unknown), 50u);
  sim::RunOptions opt;
  opt.laps = testing::full_or_sanitized(3, 1);
  auto sc = sim::make_scenario(*track, sim::Discipline::trackdrive, opt.vehicle);
  ASSERT_TRUE(sc);
  AutonomousSystemOptions o;
  o.mission.laps = opt.laps;
  auto driver = closed_loop::StackDriver::create(o, opt.sensors);
  ASSERT_TRUE(driver);
  const sim::RunResult r = sim::run(*sc, *driver, opt);
  std::printf("  mixed-1009, %d laps: %s, DOO %d, off-course %d\n", opt.laps,
              r.finished ? "finished" : r.dnf_reason.c_str(), r.doo_total, r.off_course_total);
  EXPECT_TRUE(r.finished) << r.dnf_reason;
  EXPECT_EQ(r.doo_total, 0);
  EXPECT_EQ(r.off_course_total, 0);
}

}  // namespace
}  // namespace fsd::mission
