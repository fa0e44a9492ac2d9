// SPDX-License-Identifier: MIT
#include "fsd/mission/mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using namespace fsd::mission;

TEST(Mission, NamesRoundTripAndUnknownNamesAreErrors) {
  for (MissionKind m : kAllMissions) {
    auto p = parse_mission(to_string(m));
    ASSERT_TRUE(p);
    EXPECT_EQ(*p, m);
  }
  EXPECT_EQ(*parse_mission("ebs-test"), MissionKind::ebs_test);
  const auto bad = parse_mission("drag_race");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code(), fsd::StatusCode::invalid_argument);
  EXPECT_NE(bad.error().message().find("unknown mission 'drag_race'"), std::string::npos);
  EXPECT_EQ(to_string(static_cast<MissionKind>(99)), "invalid");
}

TEST(Mission, SpecsFollowTheRules) {
  const MissionSpec a = mission_spec(MissionKind::acceleration);
  EXPECT_EQ(a.path, PathSource::acceleration_path);
  EXPECT_EQ(a.slam, SlamMode::acceleration_prior);
  EXPECT_EQ(a.stop, StopRule::brake_in_exit_lane);
  EXPECT_EQ(a.finish_distance_m, 75.0);
  const MissionSpec s = mission_spec(MissionKind::skidpad);
  EXPECT_EQ(s.path, PathSource::skidpad_path);
  EXPECT_EQ(s.slam, SlamMode::skidpad_prior);
  EXPECT_EQ(s.laps, 4);
  const MissionSpec x = mission_spec(MissionKind::autocross);
  EXPECT_EQ(x.path, PathSource::gate_tree);
  EXPECT_EQ(x.slam, SlamMode::mapping);
  EXPECT_EQ(x.laps, 1);
  const MissionSpec t = mission_spec(MissionKind::trackdrive);
  EXPECT_EQ(t.slam, SlamMode::mapping_then_localisation);
  EXPECT_EQ(t.laps, 10);
  const MissionSpec e = mission_spec(MissionKind::ebs_test);
  EXPECT_EQ(e.stop, StopRule::trigger_ebs_at_speed);
  EXPECT_NEAR(e.ebs_test_speed_mps * 3.6, 40.0, 1e-12);
  const MissionSpec i = mission_spec(MissionKind::inspection);
  EXPECT_EQ(i.path, PathSource::none);
  EXPECT_EQ(i.duration_s, 25.0);
  for (MissionKind m : kAllMissions) EXPECT_TRUE(validate(mission_spec(m)).ok()) << to_string(m);
}

TEST(Mission, ImpossibleSpecsAreRejected) {
  MissionSpec t = mission_spec(MissionKind::trackdrive);
  t.laps = 0;
  EXPECT_NE(validate(t).message().find("laps"), std::string::npos);
  MissionSpec a = mission_spec(MissionKind::acceleration);
  a.finish_distance_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(a).message().find("finish_distance_m"), std::string::npos);
  MissionSpec e = mission_spec(MissionKind::ebs_test);
  e.ebs_test_speed_mps = -1;
  EXPECT_NE(validate(e).message().find("ebs_test_speed_mps"), std::string::npos);
  MissionSpec i = mission_spec(MissionKind::inspection);
  i.duration_s = 0;
  EXPECT_NE(validate(i).message().find("duration_s"), std::string::npos);
  MissionSpec s = mission_spec(MissionKind::skidpad);
  s.laps = 3;
  EXPECT_NE(validate(s).message().find("skidpad"), std::string::npos);
}

TEST(MissionMonitor, AccelerationStopsAfterTheFinishLineAndIsDoneAtRest) {
  MissionMonitor m(mission_spec(MissionKind::acceleration));
  MissionProgress p;
  p.speed_mps = 20;
  p.distance_m = 74.9;
  EXPECT_EQ(m.update(p, false), MissionRequest::race);
  p.distance_m = 75.0;
  EXPECT_EQ(m.update(p, false), MissionRequest::stop);
  p.distance_m = 10.0;  // a bad progress value later does not restart the run
  EXPECT_EQ(m.update(p, false), MissionRequest::stop);
  EXPECT_EQ(m.update(p, true), MissionRequest::done);
  EXPECT_EQ(m.update(p, false), MissionRequest::done);
}

TEST(MissionMonitor, LapEventsCountTheirLaps) {
  for (MissionKind k : {MissionKind::autocross, MissionKind::trackdrive}) {
    MissionMonitor m(mission_spec(k));
    MissionProgress p;
    const int laps = mission_spec(k).laps;
    for (int l = 0; l < laps; ++l) {
      p.laps_completed = l;
      EXPECT_EQ(m.update(p, false), MissionRequest::race) << to_string(k) << " lap " << l;
    }
    p.laps_completed = laps;
    EXPECT_EQ(m.update(p, false), MissionRequest::stop);
    EXPECT_EQ(m.update(p, true), MissionRequest::done);
  }
}

TEST(MissionMonitor, SkidpadEndsWithItsPath) {
  MissionMonitor m(mission_spec(MissionKind::skidpad));
  MissionProgress p;
  p.laps_completed = 3;
  EXPECT_EQ(m.update(p, false), MissionRequest::race);
  p.path_finished = true;
  EXPECT_EQ(m.update(p, false), MissionRequest::stop);
}

TEST(MissionMonitor, EbsTestTriggersAtFortyKmh) {
  MissionMonitor m(mission_spec(MissionKind::ebs_test));
  MissionProgress p;
  p.speed_mps = 40.0 / 3.6 - 0.01;
  EXPECT_EQ(m.update(p, false), MissionRequest::race);
  p.speed_mps = 40.0 / 3.6;
  EXPECT_EQ(m.update(p, false), MissionRequest::trigger_ebs);
  p.speed_mps = 0;
  EXPECT_EQ(m.update(p, true), MissionRequest::done);
}

TEST(MissionMonitor, InspectionIsDoneAfterItsTime) {
  MissionMonitor m(mission_spec(MissionKind::inspection));
  MissionProgress p;
  p.t_s = 24.9;
  EXPECT_EQ(m.update(p, true), MissionRequest::race);
  p.t_s = 25.0;
  EXPECT_EQ(m.update(p, true), MissionRequest::done);
}

}  // namespace
