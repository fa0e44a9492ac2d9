// SPDX-License-Identifier: MIT
// Acceleration and Skidpad layouts: the handbook numbers measured back from
// the generated cones (circle fits, distances), colours and the driven sequence.
#include "fsd/sim/standard_layouts.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace {

using fsd::ConeColor;
using fsd::Track;
constexpr double kPi = std::numbers::pi;

struct Circle {
  Eigen::Vector2d centre;
  double radius;
};

/// Algebraic (Kasa) least-squares circle fit: x^2 + y^2 + D x + E y + F = 0.
Circle fit_circle(const std::vector<Eigen::Vector2d>& pts) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(pts.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    A(k, 0) = pts[i].x();
    A(k, 1) = pts[i].y();
    A(k, 2) = 1.0;
    b(k) = -(pts[i].squaredNorm());
  }
  const Eigen::Vector3d s = A.colPivHouseholderQr().solve(b);
  const Eigen::Vector2d c(-0.5 * s(0), -0.5 * s(1));
  return {c, std::sqrt(c.squaredNorm() - s(2))};
}

std::vector<Eigen::Vector2d> select(const Track& t, ConeColor c, bool upper) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& cone : t.of(c))
    if ((cone.position.y() > 0.0) == upper) out.push_back(cone.position);
  return out;
}

TEST(StandardLayouts, AccelerationMatchesTheHandbook) {
  const fsd::sim::AccelerationLayoutOptions o;
  auto t = fsd::sim::acceleration_layout(o);
  ASSERT_TRUE(t.has_value()) << t.error().to_string();
  EXPECT_FALSE(t->closed);
  ASSERT_EQ(t->timekeeping.size(), 2u);
  const auto& start = t->timekeeping[0];
  const auto& finish = t->timekeeping[1];
  // 75 m between the lines, both perpendicular to the straight (x axis).
  EXPECT_DOUBLE_EQ(0.5 * (finish.a + finish.b).x() - 0.5 * (start.a + start.b).x(), 75.0);
  EXPECT_DOUBLE_EQ(start.a.x(), start.b.x());
  EXPECT_DOUBLE_EQ(finish.a.x(), finish.b.x());
  // Blue left (+y), yellow right (-y), lane width 3.8 m, cones every 5 m between the lines.
  ASSERT_EQ(t->count(ConeColor::blue), 14u);
  ASSERT_EQ(t->count(ConeColor::yellow), 14u);
  for (std::size_t i = 0; i < 14; ++i) {
    const auto& b = t->of(ConeColor::blue)[i].position;
    const auto& y = t->of(ConeColor::yellow)[i].position;
    EXPECT_DOUBLE_EQ(b.y() - y.y(), 3.8);
    EXPECT_GT(b.y(), 0.0);
    EXPECT_DOUBLE_EQ(b.x(), 5.0 * static_cast<double>(i + 1));
  }
  // Big orange: two per side at each line.
  ASSERT_EQ(t->count(ConeColor::orange_big), 8u);
  int at_start = 0, at_finish = 0;
  for (const auto& c : t->of(ConeColor::orange_big)) {
    if (std::abs(c.position.x()) <= 0.3 + 1e-12) ++at_start;
    if (std::abs(c.position.x() - 75.0) <= 0.3 + 1e-12) ++at_finish;
    EXPECT_DOUBLE_EQ(std::abs(c.position.y()), 1.9);
  }
  EXPECT_EQ(at_start, 4);
  EXPECT_EQ(at_finish, 4);
  // Exit lane: small orange from the finish to 150 m, closed on the axis.
  double max_x = 0.0;
  bool closed_end = false;
  for (const auto& c : t->of(ConeColor::orange_small)) {
    EXPECT_GT(c.position.x(), 75.0);
    max_x = std::max(max_x, c.position.x());
    closed_end = closed_end || (c.position.x() == 150.0 && c.position.y() == 0.0);
  }
  EXPECT_DOUBLE_EQ(max_x, 150.0);
  EXPECT_TRUE(closed_end);
  // Start 0.3 m behind the start line, facing +x; centerline along the axis.
  EXPECT_DOUBLE_EQ(t->start.x, -0.3);
  EXPECT_DOUBLE_EQ(t->start.yaw, 0.0);
  ASSERT_TRUE(t->centerline.has_value());
  EXPECT_DOUBLE_EQ(t->centerline->front().x, -0.3);
  EXPECT_NEAR(t->centerline->back().x, 150.0, 1e-9);
  for (const auto& p : *t->centerline) {
    EXPECT_NEAR(p.y, 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(p.width_left_m, 1.9);
  }
}

TEST(StandardLayouts, SkidpadMatchesTheHandbook) {
  const fsd::sim::SkidpadLayoutOptions o;
  auto t = fsd::sim::skidpad_layout(o);
  ASSERT_TRUE(t.has_value()) << t.error().to_string();
  // Left circle (centre +y): inner blue, outer yellow. Right circle: inner yellow, outer blue.
  const Circle left_inner = fit_circle(select(*t, ConeColor::blue, true));
  const Circle left_outer = fit_circle(select(*t, ConeColor::yellow, true));
  const Circle right_inner = fit_circle(select(*t, ConeColor::yellow, false));
  const Circle right_outer = fit_circle(select(*t, ConeColor::blue, false));
  for (const Circle* c : {&left_inner, &right_inner}) EXPECT_NEAR(2.0 * c->radius, 15.25, 1e-9);
  for (const Circle* c : {&left_outer, &right_outer}) EXPECT_NEAR(2.0 * c->radius, 21.25, 1e-9);
  EXPECT_NEAR((left_inner.centre - left_outer.centre).norm(), 0.0, 1e-9);
  EXPECT_NEAR((right_inner.centre - right_outer.centre).norm(), 0.0, 1e-9);
  EXPECT_NEAR((left_inner.centre - right_inner.centre).norm(), 18.25, 1e-9);
  EXPECT_GT(left_inner.centre.y(), 0.0);
  EXPECT_NEAR(left_inner.centre.x(), 0.0, 1e-9);
  // Lane 3 m between rings; circle cones no more than 3 m apart.
  EXPECT_NEAR(left_outer.radius - left_inner.radius, 3.0, 1e-9);
  const auto inner = select(*t, ConeColor::blue, true);
  for (std::size_t i = 0; i < inner.size(); ++i)
    EXPECT_LE((inner[i] - inner[(i + 1) % inner.size()]).norm(), 3.0 + 1e-9);
  // Outer rings leave the crossing lane open: no blue/yellow cone inside |y| < 1.5 except the
  // inner rings' cones on the lane edge at the crossing.
  for (ConeColor c : {ConeColor::blue, ConeColor::yellow})
    for (const auto& cone : t->of(c)) EXPECT_GE(std::abs(cone.position.y()), 1.5 - 1e-9);
  // Entry and exit lanes 3 m wide, small orange.
  ASSERT_GT(t->count(ConeColor::orange_small), 6u);
  for (const auto& c : t->of(ConeColor::orange_small)) {
    if (c.position.y() == 0.0) {
      EXPECT_DOUBLE_EQ(c.position.x(), 20.0);  // closes the exit lane
      continue;
    }
    EXPECT_DOUBLE_EQ(std::abs(c.position.y()), 1.5);
    EXPECT_GE(std::abs(c.position.x()), 7.0);
  }
  // Timekeeping line across the crossing with four big orange cones beside it.
  ASSERT_EQ(t->timekeeping.size(), 1u);
  EXPECT_DOUBLE_EQ(t->timekeeping[0].a.x(), 0.0);
  EXPECT_DOUBLE_EQ(t->timekeeping[0].b.x(), 0.0);
  EXPECT_LT(t->timekeeping[0].a.y() * t->timekeeping[0].b.y(), 0.0);
  EXPECT_EQ(t->count(ConeColor::orange_big), 4u);
}

TEST(StandardLayouts, SkidpadCenterlineIsTheDrivenSequence) {
  const fsd::sim::SkidpadLayoutOptions o;
  auto t = fsd::sim::skidpad_layout(o);
  ASSERT_TRUE(t.has_value());
  const auto& cl = *t->centerline;
  const double rc = 9.125;
  double len = 0.0;
  for (std::size_t i = 1; i < cl.size(); ++i)
    len += std::hypot(cl[i].x - cl[i - 1].x, cl[i].y - cl[i - 1].y);
  const double expected = 15.0 + 4.0 * 2.0 * kPi * rc + 20.0;
  EXPECT_NEAR(len, expected, 0.01 * expected);  // chords of 1 m on a 9.125 m circle
  // Phases by arc length: entry (y = 0, x < 0), right circle (on the circle around
  // (0, -rc)), left circle, exit (y = 0, x > 0). Track the cumulative heading change.
  double s = 0.0, heading_change = 0.0, prev_heading = 0.0;
  double right_turn = 0.0, left_turn = 0.0;
  const double circle = 2.0 * kPi * rc * 2.0;
  for (std::size_t i = 1; i < cl.size(); ++i) {
    const double dx = cl[i].x - cl[i - 1].x, dy = cl[i].y - cl[i - 1].y;
    const double h = std::atan2(dy, dx);
    if (i > 1) heading_change = fsd::angle_diff(h, prev_heading);
    prev_heading = h;
    s += std::hypot(dx, dy);
    const Eigen::Vector2d p(cl[i].x, cl[i].y);
    if (s < 15.0 - 1.0) {
      EXPECT_NEAR(p.y(), 0.0, 1e-9);
    } else if (s > 15.0 + 1.0 && s < 15.0 + circle - 1.0) {
      EXPECT_NEAR((p - Eigen::Vector2d(0, -rc)).norm(), rc, 1e-6) << s;
      right_turn += heading_change;
    } else if (s > 15.0 + circle + 1.0 && s < 15.0 + 2.0 * circle - 1.0) {
      EXPECT_NEAR((p - Eigen::Vector2d(0, rc)).norm(), rc, 1e-6) << s;
      left_turn += heading_change;
    } else if (s > 15.0 + 2.0 * circle + 1.0) {
      EXPECT_NEAR(p.y(), 0.0, 1e-6);
      EXPECT_GT(p.x(), 0.0);
    }
  }
  // Two clockwise laps, then two counter-clockwise laps (minus the ends we skipped).
  EXPECT_NEAR(right_turn, -4.0 * kPi, 0.5);
  EXPECT_NEAR(left_turn, 4.0 * kPi, 0.5);
  EXPECT_NEAR(cl.front().x, -15.0, 1e-12);
  EXPECT_NEAR(cl.back().x, 20.0, 1e-9);
  EXPECT_NEAR(t->start.x, -15.0, 1e-12);
}

TEST(StandardLayouts, OptionsValidation) {
  std::string why;
  EXPECT_TRUE(fsd::sim::AccelerationLayoutOptions{}.valid(&why)) << why;
  EXPECT_TRUE(fsd::sim::SkidpadLayoutOptions{}.valid(&why)) << why;
  fsd::sim::AccelerationLayoutOptions a;
  a.length_m = -75.0;
  auto at = fsd::sim::acceleration_layout(a);
  ASSERT_FALSE(at.has_value());
  EXPECT_EQ(at.error().code(), fsd::StatusCode::invalid_argument);
  EXPECT_NE(at.error().message().find("length_m"), std::string::npos);
  a = {};
  a.big_orange_offset_m = 3.0;
  EXPECT_FALSE(a.valid(&why));
  fsd::sim::SkidpadLayoutOptions s;
  s.inner_diameter_m = 25.0;
  auto st = fsd::sim::skidpad_layout(s);
  ASSERT_FALSE(st.has_value());
  EXPECT_NE(st.error().message().find("inner_diameter_m"), std::string::npos);
  s = {};
  s.laps_per_circle = 0;
  EXPECT_FALSE(s.valid(&why));
  s = {};
  s.lane_width_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s.valid(&why));
  s = {};
  s.start_distance_m = 30.0;
  EXPECT_FALSE(s.valid(&why));
}

}  // namespace
