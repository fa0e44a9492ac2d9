// SPDX-License-Identifier: MIT
// ReferencePath, QSS speed profile and actuators against closed-form results.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "fsd/sim/actuators.hpp"
#include "fsd/sim/qss_profile.hpp"
#include "fsd/sim/reference_path.hpp"

namespace {

using fsd::CenterlinePoint;
using fsd::sim::ReferencePath;
constexpr double kPi = std::numbers::pi;

std::vector<CenterlinePoint> circle(double r, int n, double width = 1.5) {
  std::vector<CenterlinePoint> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    pts.push_back({r * std::cos(a), r * std::sin(a), width, width});
  }
  return pts;
}

TEST(ReferencePath, CircleLengthCurvatureAndProjection) {
  const double r = 20.0;
  const auto path = ReferencePath::create(circle(r, 2000), true, 0.25);
  ASSERT_TRUE(path);
  EXPECT_NEAR(path->length_m(), 2.0 * kPi * r, 1e-3 * r);
  for (double s : {0.0, 10.0, 60.0, 120.0}) EXPECT_NEAR(path->curvature_at(s), 1.0 / r, 1e-3);
  // A point 1 m inside the circle (left of a counter-clockwise path) at angle 1 rad.
  const auto p = path->project({(r - 1.0) * std::cos(1.0), (r - 1.0) * std::sin(1.0)});
  EXPECT_NEAR(p.lateral_m, 1.0, 1e-3);
  EXPECT_NEAR(p.s_m, r * 1.0, 1e-2);
  EXPECT_NEAR(path->heading_at(r * 1.0), 1.0 + kPi / 2, 1e-3);
  EXPECT_NEAR(path->normalise(-1.0), path->length_m() - 1.0, 1e-12);
}

TEST(ReferencePath, RejectsBadInput) {
  EXPECT_FALSE(ReferencePath::create({{0, 0, 1, 1}, {1, 0, 1, 1}}, false));
  auto pts = circle(5, 10);
  pts[3].x = std::nan("");
  const auto bad = ReferencePath::create(pts, true);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message().find("point 3 is not finite"), std::string::npos);
}

fsd::VehicleParams simple_car() {
  fsd::VehicleParams p;
  p.downforce_area_m2 = 0.0;
  p.drag_area_m2 = 0.0;
  p.rolling_resistance = 0.0;
  return p;
}

TEST(QssProfile, SteadyCircleSpeedIsSqrtMuGR) {
  const fsd::VehicleParams p = simple_car();
  const double r = 15.0;
  const auto path = ReferencePath::create(circle(r, 2000), true, 0.25);
  ASSERT_TRUE(path);
  const auto prof = fsd::sim::qss_profile(*path, p);
  const double mu = std::min(p.tire_front.D, p.tire_rear.D);
  const double v = std::sqrt(mu * p.gravity_mps2 * r);
  for (double s : prof.speed_mps) EXPECT_NEAR(s, v, 1e-2 * v);
  EXPECT_NEAR(prof.flying_lap_s, 2 * kPi * r / v, 1e-2 * 2 * kPi * r / v);
}

TEST(QssProfile, StandingStartOnAStraightIsConstantAcceleration) {
  fsd::VehicleParams p = simple_car();
  p.max_power_W = 1e9;  // force-limited: a = F/m
  std::vector<CenterlinePoint> line;
  for (int i = 0; i <= 100; ++i) line.push_back({i * 1.0, 0.0, 1.5, 1.5});
  const auto path = ReferencePath::create(line, false, 0.1);
  ASSERT_TRUE(path);
  fsd::sim::QssOptions o;
  o.max_speed_mps = 1000;
  const auto prof = fsd::sim::qss_profile(*path, p, o);
  const double a = p.max_drive_force_N / p.mass_kg;
  // From rest at constant acceleration: v(s) = sqrt(2 a s), 100 m take sqrt(2 L / a).
  for (std::size_t i = 0; i < prof.standing_speed_mps.size(); ++i)
    EXPECT_NEAR(prof.standing_speed_mps[i], std::sqrt(2 * a * path->s_of(i)), 1e-9 + 1e-6 * i);
  EXPECT_NEAR(prof.standing_lap_s, std::sqrt(2 * 100.0 / a), 0.01);
  // The free-start profile is capped only by max_speed_mps on a straight.
  EXPECT_DOUBLE_EQ(prof.speed_mps[50], 1000.0);
}

TEST(QssProfile, TimeFromRestOnAWideCircleIsConstantAccelerationThenTopSpeed) {
  // A 2 km circle (no cornering limit below 20 m/s), no drag, no power limit: from rest the
  // car accelerates at F/m up to the 20 m/s cap. Timed from 1 m after the rest point over
  // one lap L: (v/a - sqrt(2 * 1 m / a)) + (1 m + L - v^2 / 2a) / v.
  fsd::VehicleParams p = simple_car();
  p.max_power_W = 1e9;
  const double r = 2000.0;
  const auto path = ReferencePath::create(circle(r, 4000), true, 0.25);
  ASSERT_TRUE(path);
  fsd::sim::QssOptions o;
  o.max_speed_mps = 20.0;
  const auto prof = fsd::sim::qss_profile(*path, p, o);
  const double a = p.max_drive_force_N / p.mass_kg, v = 20.0, lap = path->length_m();
  const double expected = (v / a - std::sqrt(2.0 * 1.0 / a)) + (1.0 + lap - v * v / (2.0 * a)) / v;
  EXPECT_NEAR(fsd::sim::qss_time_from_rest(*path, prof, p, 100.0, 101.0, lap), expected, 0.02);
  // Across s = 0 (rest 0.5 m before the end of the path) and with s beyond one lap: the same.
  EXPECT_NEAR(fsd::sim::qss_time_from_rest(*path, prof, p, lap - 0.5, 0.5, lap), expected, 0.02);
  EXPECT_NEAR(fsd::sim::qss_time_from_rest(*path, prof, p, lap + 100.0, 101.0, lap), expected, 0.02);
  // Longer than the flying lap by the acceleration: L / v + v / 2a - (the first metre's share).
  EXPECT_GT(fsd::sim::qss_time_from_rest(*path, prof, p, 100.0, 101.0, lap), prof.flying_lap_s + 0.5);
  // Positions or lengths that are not finite give 0, not a lap of garbage.
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(fsd::sim::qss_time_from_rest(*path, prof, p, nan, 101.0, lap), 0.0);
  EXPECT_EQ(fsd::sim::qss_time_from_rest(*path, prof, p, 100.0, inf, lap), 0.0);
  EXPECT_EQ(fsd::sim::qss_time_from_rest(*path, prof, p, 100.0, 101.0, inf), 0.0);
  EXPECT_EQ(fsd::sim::qss_time_from_rest(*path, prof, p, 100.0, 101.0, -1.0), 0.0);
  // An open path has no such lap.
  std::vector<CenterlinePoint> line;
  for (int i = 0; i <= 100; ++i) line.push_back({i * 1.0, 0.0, 1.5, 1.5});
  const auto open = ReferencePath::create(line, false, 0.1);
  ASSERT_TRUE(open);
  EXPECT_EQ(fsd::sim::qss_time_from_rest(*open, fsd::sim::qss_profile(*open, p, o), p, 0.0, 1.0, 50.0), 0.0);
}

TEST(Actuators, SteeringLockToLockTakesAtLeastTheConfiguredTime) {
  fsd::VehicleParams p;
  p.steer_time_constant_s = 0.0;  // pure rate limit
  fsd::sim::SteeringActuator s(p);
  s.reset(-p.max_steer_rad);
  double t = 0.0;
  while (s.angle_rad() < p.max_steer_rad - 1e-9 && t < 2.0) {
    s.step(10.0, 0.001);  // request beyond the end stop: saturates
    t += 0.001;
  }
  EXPECT_NEAR(t, p.lock_to_lock_time_s, 0.002);
  EXPECT_DOUBLE_EQ(s.step(std::nan(""), 0.001), p.max_steer_rad);  // NaN request: hold
}

TEST(Actuators, DrivetrainLimits) {
  const fsd::VehicleParams p;
  const fsd::sim::Drivetrain d(p);
  EXPECT_DOUBLE_EQ(d.force(1e6, 10.0), p.max_drive_force_N);
  EXPECT_DOUBLE_EQ(d.force(1e6, 40.0), p.max_power_W / 40.0);
  // Braking is capped by tyre friction (1.5 x m g here) before the brake limit.
  const double friction = std::min(p.tire_front.D, p.tire_rear.D) * p.mass_kg * p.gravity_mps2;
  EXPECT_DOUBLE_EQ(d.force(-1e6, 10.0), -std::min(p.max_recuperation_force_N + p.max_brake_force_N, friction));
  EXPECT_DOUBLE_EQ(d.force(-500.0, 10.0), -500.0);
  EXPECT_DOUBLE_EQ(d.force(-1000, 0.0), 0.0);  // brakes do not push a car at rest
  EXPECT_DOUBLE_EQ(d.force(std::nan(""), 5.0), 0.0);
  EXPECT_DOUBLE_EQ(d.recuperated(-5000), -p.max_recuperation_force_N);
}

}  // namespace
