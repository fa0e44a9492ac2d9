// SPDX-License-Identifier: MIT
// The finish line is where the track says it is: the stack counts laps on the line marked
// by the big orange cones it maps (the simulator places them when a layout gives only the
// timing points), or on a configured offset without any, and after the last lap it stops
// past that line. Truth: the simulator's own timekeeping line and lap count, and where the
// car came to rest along the lane.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "fsd/mission/autonomous_system.hpp"
#include "fsd/sim.hpp"
#include "sanitizer_build.hpp"
#include "fsd/closed_loop/stack_driver.hpp"

namespace fsd::mission {
namespace {

enum class LineMarks { big_orange_in_file, timing_points_only, none };

const char* to_text(LineMarks m) {
  switch (m) {
    case LineMarks::big_orange_in_file: return "big orange cones";
    case LineMarks::timing_points_only: return "timing points (the simulator marks them)";
    case LineMarks::none: return "no cones (configured offset)";
  }
  return "";
}

struct LineRun {
  sim::RunResult run;
  StackOutput last;
};

/// A generated layout with the timekeeping line `ahead_m` in front of the start pose.
LineRun drive_with_line(double ahead_m, LineMarks marks, MissionKind kind) {
  sim::TrackGeneratorOptions g;
  g.min_start_straight_m = 22.0;
  g.start_behind_line_m = ahead_m;
  g.big_orange_cones = marks == LineMarks::big_orange_in_file;
  auto track = sim::generate_track(11, g);
  EXPECT_TRUE(track) << track.error().message();
  sim::RunOptions opt;
  opt.laps = kind == MissionKind::trackdrive ? 2 : 1;
  sim::ScenarioOptions so;
  so.mark_timing_lines = marks != LineMarks::none;
  const sim::Discipline d = kind == MissionKind::trackdrive ? sim::Discipline::trackdrive : sim::Discipline::autocross;
  auto sc = sim::make_scenario(*track, d, opt.vehicle, so);
  EXPECT_TRUE(sc) << sc.error().message();
  AutonomousSystemOptions o;
  o.mission = mission_spec(kind);
  o.mission.laps = opt.laps;
  // Without cones the team configures where its line is (measured at the venue).
  if (marks == LineMarks::none) o.laps.finish_line.fallback_offset_m = ahead_m;
  auto driver = closed_loop::StackDriver::create(o, opt.sensors);
  EXPECT_TRUE(driver) << driver.error().message();
  LineRun r;
  r.run = sim::run(*sc, *driver, opt);
  r.last = driver->last();
  std::printf("  %s, line %.0f m ahead, %s: %s, laps %zu (stack %d), stopped %.2f m past the line, DOO %d\n",
              std::string(to_string(kind)).c_str(), ahead_m, to_text(marks),
              r.run.finished ? "finished" : r.run.dnf_reason.c_str(), r.run.laps.size(), r.last.laps,
              r.run.stop_past_line_m, r.run.doo_total);
  return r;
}

void expect_clean_finish(const LineRun& r, int laps, const std::string& what) {
  const VehicleParams car;
  const double car_length = car.wheelbase_m() + car.front_overhang_m + car.rear_overhang_m;
  EXPECT_TRUE(r.run.finished) << what << ": " << r.run.dnf_reason;
  EXPECT_EQ(static_cast<int>(r.run.laps.size()), laps) << what;
  EXPECT_EQ(r.last.laps, laps) << what;  // the stack counted the simulator's laps
  EXPECT_GE(r.run.stop_past_line_m, car_length) << what;
  EXPECT_LE(r.run.stop_past_line_m, 60.0) << what;  // on the start straight, not a lap later
  EXPECT_EQ(r.run.doo_total, 0) << what;
  EXPECT_EQ(r.last.fault, StackFault::none) << what << ": " << r.last.reason;
}

TEST(FinishLine, TrackdriveCountsAndStopsPastTheMarkedLine) {
  const int n = testing::full_or_sanitized(4, 1);
  const double ahead[4] = {10.0, 0.0, 3.0, 6.0};
  for (int k = 0; k < n; ++k)
    for (LineMarks m : {LineMarks::big_orange_in_file, LineMarks::timing_points_only, LineMarks::none}) {
      const LineRun r = drive_with_line(ahead[k], m, MissionKind::trackdrive);
      expect_clean_finish(r, 2, "trackdrive, line " + std::to_string(ahead[k]) + " m ahead, " + to_text(m));
    }
}

TEST(FinishLine, AutocrossCountsAndStopsPastTheMarkedLine) {
  const int n = testing::full_or_sanitized(4, 1);
  const double ahead[4] = {10.0, 0.0, 3.0, 6.0};
  for (int k = 0; k < n; ++k)
    for (LineMarks m : {LineMarks::big_orange_in_file, LineMarks::timing_points_only, LineMarks::none}) {
      const LineRun r = drive_with_line(ahead[k], m, MissionKind::autocross);
      expect_clean_finish(r, 1, "autocross, line " + std::to_string(ahead[k]) + " m ahead, " + to_text(m));
    }
}

}  // namespace
}  // namespace fsd::mission
