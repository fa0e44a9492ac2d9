// SPDX-License-Identifier: MIT
// Scoring on hand-built trajectories with known results.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fsd/sim/cone_contact.hpp"
#include "fsd/sim/lap_timer.hpp"
#include "fsd/sim/skidpad_scoring.hpp"

namespace {

using Eigen::Vector2d;
using fsd::sim::LineCrossingDetector;
constexpr double kPi = std::numbers::pi;

TEST(LapTimer, InterpolatesCrossingsAndIgnoresReverseAndBounce) {
  LineCrossingDetector line({{10.0, -3.0}, {10.0, 3.0}}, {1.0, 0.0}, 1.0);
  // Moving at 4 m/s along x sampled every 0.1 s: crosses x=10 at t = 2.5 s exactly.
  std::vector<double> crossings;
  for (int k = 0; k < 100; ++k) {
    const double t0 = 0.1 * k, t1 = 0.1 * (k + 1);
    if (auto c = line.update({4.0 * t0, 0.5}, t0, {4.0 * t1, 0.5}, t1)) crossings.push_back(*c);
  }
  ASSERT_EQ(crossings.size(), 1u);
  EXPECT_NEAR(crossings[0], 2.5, 1e-12);
  // Backwards: not a crossing. Beside the line (|y| > 3): not a crossing.
  LineCrossingDetector l2({{10.0, -3.0}, {10.0, 3.0}}, {1.0, 0.0}, 1.0);
  EXPECT_FALSE(l2.update({11, 0}, 0, {9, 0}, 1));
  EXPECT_FALSE(l2.update({9, 4}, 0, {11, 4}, 1));
  // Bounce within the debounce interval is ignored, a real lap later is counted.
  EXPECT_TRUE(l2.update({9, 0}, 1.0, {11, 0}, 1.5));
  EXPECT_FALSE(l2.update({9, 0}, 1.6, {11, 0}, 1.7));
  EXPECT_TRUE(l2.update({9, 0}, 30.0, {11, 0}, 30.5));
}

TEST(LapTimer, KnownLapTimesOnACircle) {
  // Drive a circle of radius 10 m at 1 rad/s: one lap = 2 pi s.
  LineCrossingDetector line({{8.0, 0.0}, {12.0, 0.0}}, {0.0, 1.0}, 1.0);
  std::vector<double> c;
  const double dt = 0.01;
  for (int k = 0; k < 3000; ++k) {
    const double t0 = k * dt, t1 = t0 + dt;
    const Vector2d p0(10 * std::cos(t0 - 0.5), 10 * std::sin(t0 - 0.5));
    const Vector2d p1(10 * std::cos(t1 - 0.5), 10 * std::sin(t1 - 0.5));
    if (auto x = line.update(p0, t0, p1, t1)) c.push_back(*x);
  }
  ASSERT_GE(c.size(), 4u);
  // Crossing times are exact up to the chord interpolation (< 1e-5 s here).
  EXPECT_NEAR(c[0], 0.5, 1e-4);
  for (std::size_t i = 1; i < c.size(); ++i) EXPECT_NEAR(c[i] - c[i - 1], 2 * kPi, 1e-4);
}

TEST(ConeContact, FootprintAgainstConeBase) {
  fsd::VehicleParams p;  // front = lf + overhang = 1.35 m, rear = 1.18 m, half width 0.725 m
  std::vector<fsd::sim::WorldCone> cones = {
      {{1.35 + 0.114 - 0.001, 0.0}, 0.114, fsd::ConeColor::blue},   // just touching the front
      {{1.35 + 0.114 + 0.001, 0.0}, 0.114, fsd::ConeColor::blue},   // just clear
      {{0.0, 0.725 + 0.1425 - 0.001}, 0.1425, fsd::ConeColor::orange_big},  // touching the side
      {{-1.18 - 0.2, 0.0}, 0.114, fsd::ConeColor::yellow},          // clear behind
  };
  fsd::sim::ConeContact contact(cones, p);
  EXPECT_EQ(contact.update({0.0, 0.0, 0.0}), 2);
  EXPECT_TRUE(contact.was_hit(0));
  EXPECT_FALSE(contact.was_hit(1));
  EXPECT_TRUE(contact.was_hit(2));
  EXPECT_EQ(contact.update({0.0, 0.0, 0.0}), 0);  // each cone counts once
  // Rotated by 90 deg the front points along +y: cone 2 is now hit at the front? it is
  // 0.866 m ahead, inside the footprint; already counted, so still 2 in total.
  EXPECT_EQ(contact.update({0.0, 0.0, kPi / 2}), 0);
  EXPECT_EQ(contact.hits(), 2u);
}

// A skidpad lap: full circle of heading change with the given sign, one crossing per lap.
void drive_laps(fsd::sim::SkidpadScorer& s, const std::vector<int>& signs, double lap_time,
                double t0 = 10.0) {
  double t = t0;
  s.crossing(t);
  for (int sign : signs) {
    for (int k = 0; k < 100; ++k) s.add_heading_change(sign * 2 * kPi / 100);
    t += lap_time;
    s.crossing(t);
    lap_time += 0.1;
  }
}

TEST(SkidpadScoring, RightRightLeftLeftIsTimedOnTheSecondLaps) {
  fsd::sim::SkidpadScorer s;
  drive_laps(s, {-1, -1, +1, +1}, 5.0);  // laps 5.0, 5.1, 5.2, 5.3 s
  const auto r = s.result();
  ASSERT_TRUE(r.sequence_ok) << r.error;
  EXPECT_NEAR(r.right_timed_s, 5.1, 1e-12);
  EXPECT_NEAR(r.left_timed_s, 5.3, 1e-12);
  EXPECT_NEAR(r.time_s, 5.2, 1e-12);
}

TEST(SkidpadScoring, WrongSequencesAreRejectedWithAReason) {
  {
    fsd::sim::SkidpadScorer s;
    drive_laps(s, {+1, +1, -1, -1}, 5.0);
    const auto r = s.result();
    EXPECT_FALSE(r.sequence_ok);
    EXPECT_EQ(r.error, "lap 1 on the left circle, expected right");
  }
  {
    fsd::sim::SkidpadScorer s;
    drive_laps(s, {-1, -1, +1}, 5.0);
    EXPECT_EQ(s.result().error, "only 3 of 4 laps completed");
  }
  {
    fsd::sim::SkidpadScorer s;
    drive_laps(s, {-1, -1, -1, +1, +1}, 5.0);
    EXPECT_EQ(s.result().error, "5 laps driven, expected 4");
  }
  {
    fsd::sim::SkidpadScorer s;  // a lap with only half a circle (cut across)
    s.crossing(0.0);
    for (int sign : {-1, -1, +1, +1}) {
      const int steps = sign > 0 ? 50 : 100;
      for (int k = 0; k < steps; ++k) s.add_heading_change(sign * 2 * kPi / 100);
      s.crossing(1.0 + s.laps_done() * 5.0);
    }
    EXPECT_EQ(s.result().error, "lap 3 is not a full circle");
  }
}

}  // namespace
