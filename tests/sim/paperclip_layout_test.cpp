// SPDX-License-Identifier: MIT
// The paperclip layout: exact geometry (centerline length, hairpin diameter, lane width,
// start pose before the line) checked with the rules checker, and bad options refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fsd/sim/paperclip_layout.hpp"
#include "fsd/sim/track_rules.hpp"

namespace {

TEST(Paperclip, GeometryMeetsTheRulesButTheLapLength) {
  for (double straight : {40.0, 80.0})
    for (double width : {3.0, 4.0, 5.0}) {
      fsd::sim::PaperclipOptions o;
      o.straight_m = straight;
      o.lane_width_m = width;
      o.hairpin_outside_diameter_m = std::max(9.0, 2.0 * (width + 1.0));
      const auto t = fsd::sim::paperclip_layout(o);
      ASSERT_TRUE(t) << t.error().message();
      const double rc = 0.5 * o.hairpin_outside_diameter_m - 0.5 * width;
      double length = 0.0;
      const auto& c = *t->centerline;
      for (std::size_t i = 0; i < c.size(); ++i) {
        const auto& a = c[i];
        const auto& b = c[(i + 1) % c.size()];
        length += std::hypot(b.x - a.x, b.y - a.y);
      }
      // The samples are 0.5 m chords: on the hairpins they are ~0.02 m short of the arcs.
      EXPECT_NEAR(length, 2.0 * straight + 2.0 * std::numbers::pi * rc, 0.03);
      const auto report = fsd::sim::check_track_rules(*t);
      ASSERT_TRUE(report);
      for (const auto& v : report->violations)
        EXPECT_EQ(v.rule, fsd::sim::TrackRule::lap_length) << t->name << ": " << v.message;
      const auto [lo, hi] = t->lane_width_range_m();
      EXPECT_NEAR(lo, width, 0.05) << t->name;
      // The start pose is on the centerline before the timekeeping line, facing along it.
      const Eigen::Vector2d line_mid = 0.5 * (t->timekeeping[0].a + t->timekeeping[0].b);
      const Eigen::Vector2d to_line = line_mid - t->start.translation();
      EXPECT_NEAR(to_line.norm(), o.start_behind_line_m, 1e-9);
      EXPECT_GT(to_line.dot(Eigen::Vector2d(std::cos(t->start.yaw), std::sin(t->start.yaw))), 0.0);
      EXPECT_EQ(t->count(fsd::ConeColor::orange_big), 4u);
    }
}

TEST(Paperclip, ImpossibleOptionsAreRefusedByName) {
  fsd::sim::PaperclipOptions o;
  o.hairpin_outside_diameter_m = 7.0;  // 3.5 m outside radius < 3 m lane + 1 m inner radius
  auto t = fsd::sim::paperclip_layout(o);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message().find("outside radius"), std::string::npos);
  o = {};
  o.straight_m = std::nan("");
  t = fsd::sim::paperclip_layout(o);
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message().find("straight_m"), std::string::npos);
  o = {};
  o.lane_width_m = -3.0;
  EXPECT_FALSE(fsd::sim::paperclip_layout(o));
}

}  // namespace
