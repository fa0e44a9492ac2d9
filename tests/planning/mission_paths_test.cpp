// SPDX-License-Identifier: MIT
#include "fsd/planning/mission_paths.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "alloc_counter.hpp"

namespace {

using namespace fsd::planning;
constexpr double kPi = std::numbers::pi;

TEST(MissionPaths, AccelerationIsAStraightWithABrakingLane) {
  AccelerationOptions o;
  o.origin = {10.0, -3.0, kPi / 2};  // start line centre at (10, -3), driving towards +y
  const auto p = acceleration_path(o);
  ASSERT_TRUE(p) << p.error().to_string();
  EXPECT_NEAR(p->spline.length_m(), 0.3 + 75.0 + 100.0, 1e-6);
  for (double s = 0; s <= p->spline.length_m(); s += 1.3) {
    const Eigen::Vector2d q = p->spline.position(s);
    EXPECT_NEAR(q.x(), 10.0, 1e-9);
    EXPECT_NEAR(q.y(), -3.0 - 0.3 + s, 1e-6);
    EXPECT_NEAR(p->spline.heading(s), kPi / 2, 1e-9);
    EXPECT_NEAR(p->spline.curvature(s), 0.0, 1e-9);
  }
  EXPECT_EQ(p->phase_at(10.0), MissionPhase::acceleration);
  EXPECT_NEAR(p->phase_begin_m(MissionPhase::braking), 75.3, 1e-6);  // the finish line
  EXPECT_EQ(p->phase_at(80.0), MissionPhase::braking);
  EXPECT_EQ(p->phase_at(1000.0), MissionPhase::finished);
}

TEST(MissionPaths, SkidpadFollowsTheRulesGeometry) {
  SkidpadOptions o;
  const double R = o.centerline_radius_m();
  EXPECT_NEAR(R, 9.125, 1e-12);  // (15.25 / 2 + 21.25 / 2) / 2; centres 18.25 m apart
  const auto p = skidpad_path(o);
  ASSERT_TRUE(p) << p.error().to_string();
  const double lap = 2 * kPi * R;
  EXPECT_NEAR(p->spline.length_m(), 15.0 + 4 * lap + 20.0, 0.02 * lap);
  const double r1 = p->phase_begin_m(MissionPhase::right_lap_1);
  const double l1 = p->phase_begin_m(MissionPhase::left_lap_1);
  const double ex = p->phase_begin_m(MissionPhase::exit);
  EXPECT_NEAR(r1, 15.0, 0.01);  // arc length of the spline, not of the polyline
  EXPECT_NEAR(l1 - r1, 2 * lap, 0.01 * lap);
  EXPECT_NEAR(ex - l1, 2 * lap, 0.01 * lap);
  // On the circles: distance to the right centre (0, -R) then the left one (0, +R),
  // clockwise then counter-clockwise.
  // Away from the curvature jumps (line -> circle, right -> left) the spline is the
  // circle to millimetres; within two point spacings of a jump it smooths the corner
  // (a few centimetres).
  for (double s = r1; s < l1; s += 0.9) {
    const bool near_jump = s < r1 + 8.5 || s > l1 - 8.5;
    const double e = (p->spline.position(s) - Eigen::Vector2d(0, -R)).norm() - R;
    EXPECT_NEAR(e, 0.0, near_jump ? 0.1 : 0.01) << s;
    if (!near_jump) {
      EXPECT_NEAR(p->spline.curvature(s), -1.0 / R, 0.1 / R) << s;
    }
  }
  for (double s = l1; s < ex; s += 0.9) {
    const bool near_jump = s < l1 + 8.5 || s > ex - 8.5;
    const double e = (p->spline.position(s) - Eigen::Vector2d(0, R)).norm() - R;
    EXPECT_NEAR(e, 0.0, near_jump ? 0.1 : 0.01) << s;
    if (!near_jump) {
      EXPECT_NEAR(p->spline.curvature(s), 1.0 / R, 0.1 / R) << s;
    }
  }
  // Entry and exit on the axis through the crossing point.
  for (double s = 0; s < r1; s += 1.0) EXPECT_NEAR(p->spline.position(s).y(), 0.0, 0.1);
  for (double s = ex; s < p->spline.length_m(); s += 1.0) EXPECT_NEAR(p->spline.position(s).y(), 0.0, 0.1);
}

// Impossible options are an error naming the field (the options were never checked).
TEST(MissionPaths, SequencerRefusesImpossibleOptions) {
  const auto p = skidpad_path();
  ASSERT_TRUE(p);
  MissionSequencerOptions o;
  o.window_m = 0.0;
  const auto refused = MissionSequencer::create(*p, o);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code(), fsd::StatusCode::invalid_argument);
  EXPECT_NE(refused.error().message().find("window_m"), std::string::npos) << refused.error().message();
  o.window_m = 3.0;
  auto seq = MissionSequencer::create(*p, o);
  ASSERT_TRUE(seq) << seq.error().message();
  const Eigen::Vector2d on_path = p->spline.position(2.0);  // 2 m along the path
  EXPECT_NEAR(seq->update(fsd::Pose2d{on_path.x(), on_path.y(), 0.0}).progress_m, 2.0, 1e-3);
}

TEST(MissionPaths, SequencerCountsLapsThroughTheCrossing) {
  const auto p = skidpad_path();
  ASSERT_TRUE(p);
  MissionSequencer seq(*p);
  const double R = SkidpadOptions{}.centerline_radius_m();
  // Drive the analytic path 0.5 m per step, 0.2 m off the line to the left.
  std::vector<MissionPhase> seen;
  std::vector<int> laps;
  seen.reserve(64);
  laps.reserve(64);
  fsd::testing::AllocationCounter counter;
  for (double s = 0; s < p->spline.length_m() - 0.5; s += 0.5) {
    const Eigen::Vector2d q = p->spline.position(s);
    const double h = p->spline.heading(s);
    const Eigen::Vector2d off = q + 0.2 * Eigen::Vector2d(-std::sin(h), std::cos(h));
    const auto st = seq.update({off.x(), off.y(), h});
    EXPECT_NEAR(st.progress_m, s, 0.1) << s;  // never jumps at the crossing
    EXPECT_NEAR(st.lateral_offset_m, 0.2, 0.02);
    if (seen.empty() || seen.back() != st.phase) {
      seen.push_back(st.phase);
      laps.push_back(st.lap);
    }
  }
  EXPECT_EQ(counter.count(), 0u);
  const std::vector<MissionPhase> expected = {MissionPhase::entry,      MissionPhase::right_lap_1,
                                              MissionPhase::right_lap_2, MissionPhase::left_lap_1,
                                              MissionPhase::left_lap_2, MissionPhase::exit};
  EXPECT_EQ(seen, expected);
  EXPECT_EQ(laps, (std::vector<int>{0, 1, 2, 1, 2, 0}));
  // The crossing point itself, after the first right lap, stays in right lap 2.
  MissionSequencer s2(*p);
  for (double s = 0; s < 15.0 + 2 * kPi * R + 1.0; s += 0.5) {
    const Eigen::Vector2d q = p->spline.position(s);
    s2.update({q.x(), q.y(), 0.0});
  }
  EXPECT_EQ(s2.state().phase, MissionPhase::right_lap_2);
  // Bad poses leave the state unchanged.
  const auto before = s2.state();
  const auto after = s2.update({std::nan(""), 0.0, 0.0});
  EXPECT_EQ(after.progress_m, before.progress_m);
}

TEST(MissionPaths, BadOptionsAreRejected) {
  AccelerationOptions a;
  a.length_m = -1;
  EXPECT_FALSE(acceleration_path(a));
  a = {};
  a.origin.x = std::nan("");
  EXPECT_FALSE(acceleration_path(a));
  SkidpadOptions s;
  s.inner_diameter_m = 30.0;
  std::string why;
  EXPECT_FALSE(s.valid(&why));
  EXPECT_NE(why.find("diameter"), std::string::npos);
  EXPECT_FALSE(skidpad_path(s));
  s = {};
  s.circle_distance_m = 25.0;
  EXPECT_FALSE(skidpad_path(s));
  s = {};
  s.laps_per_side = 0;
  EXPECT_FALSE(skidpad_path(s));
  MissionSequencerOptions m;
  m.window_m = 0;
  EXPECT_FALSE(m.valid(nullptr));
}

}  // namespace
