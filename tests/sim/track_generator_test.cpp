// SPDX-License-Identifier: MIT
// Track generator: 200 seeds all pass the rules checker and have the promised
// structure (colours, start line, start pose, centerline); deterministic per seed.
#include "fsd/sim/track_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fsd/sim/track_rules.hpp"

namespace {

using fsd::ConeColor;
using fsd::Track;
using fsd::sim::TrackGeneratorOptions;

struct Nearest {
  double distance = std::numeric_limits<double>::infinity();
  std::size_t segment = 0;
  double side = 0.0;  ///< > 0: point left of the centerline direction
};

Nearest nearest_on_centerline(const std::vector<fsd::CenterlinePoint>& cl, Eigen::Vector2d p) {
  // Plain doubles: this runs ~25 M times in the 200-track test (Debug build).
  Nearest best;
  const double px = p.x(), py = p.y();
  for (std::size_t i = 0; i < cl.size(); ++i) {
    const auto& a = cl[i];
    const auto& b = cl[(i + 1) % cl.size()];
    const double dx = b.x - a.x, dy = b.y - a.y, ex = px - a.x, ey = py - a.y;
    const double t = std::clamp((ex * dx + ey * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    const double d2 = (ex - t * dx) * (ex - t * dx) + (ey - t * dy) * (ey - t * dy);
    if (d2 < best.distance) {
      best.distance = d2;
      best.segment = i;
      best.side = dx * ey - dy * ex;
    }
  }
  best.distance = std::sqrt(best.distance);
  return best;
}

double signed_area(const std::vector<fsd::CenterlinePoint>& cl) {
  double a = 0.0;
  for (std::size_t i = 0; i < cl.size(); ++i) {
    const auto& p = cl[i];
    const auto& q = cl[(i + 1) % cl.size()];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

double centerline_length(const std::vector<fsd::CenterlinePoint>& cl) {
  double l = 0.0;
  for (std::size_t i = 0; i < cl.size(); ++i) {
    const auto& p = cl[i];
    const auto& q = cl[(i + 1) % cl.size()];
    l += std::hypot(q.x - p.x, q.y - p.y);
  }
  return l;
}

void expect_structure(const Track& t, const TrackGeneratorOptions& o, std::uint64_t seed) {
  ASSERT_TRUE(t.closed);
  ASSERT_TRUE(t.centerline.has_value());
  const auto& cl = *t.centerline;
  ASSERT_GT(cl.size(), 100u);
  const double w = cl.front().width_left_m + cl.front().width_right_m;
  EXPECT_GE(w, o.min_lane_width_m - 1e-12);
  EXPECT_LE(w, o.max_lane_width_m + 1e-12);
  const double len = centerline_length(cl);
  EXPECT_GE(len, o.min_lap_length_m - 2.0) << seed;
  EXPECT_LE(len, o.max_lap_length_m + 1e-6) << seed;
  EXPECT_EQ(signed_area(cl) > 0.0, !o.clockwise) << seed;
  // Blue cones on the left at lane/2, yellow on the right.
  for (ConeColor c : {ConeColor::blue, ConeColor::yellow}) {
    ASSERT_GT(t.count(c), 20u);
    for (const auto& cone : t.of(c)) {
      const auto n = nearest_on_centerline(cl, cone.position);
      EXPECT_NEAR(n.distance, 0.5 * w, 0.05) << seed;
      EXPECT_EQ(n.side > 0.0, c == ConeColor::blue) << seed;
    }
  }
  // Timekeeping line through the first centerline point, across the lane,
  // four big orange cones at it, start pose 0.3 m behind it facing along the lane.
  ASSERT_EQ(t.timekeeping.size(), 1u);
  const auto& line = t.timekeeping.front();
  const Eigen::Vector2d c0(cl[0].x, cl[0].y), c1(cl[1].x, cl[1].y);
  const Eigen::Vector2d dir = (c1 - c0).normalized();
  EXPECT_NEAR((0.5 * (line.a + line.b) - c0).norm(), 0.0, 1e-9);
  EXPECT_NEAR((line.b - line.a).dot(dir), 0.0, 1e-9);
  EXPECT_NEAR((line.b - line.a).norm(), w + 2.0 * o.timekeeping_overhang_m, 1e-9);
  ASSERT_EQ(t.count(ConeColor::orange_big), 4u);
  for (const auto& cone : t.of(ConeColor::orange_big))
    EXPECT_NEAR((cone.position - c0).norm(), std::hypot(0.5 * w, o.big_orange_offset_m), 1e-9);
  const Eigen::Vector2d sp(t.start.x, t.start.y);
  EXPECT_NEAR((c0 - sp).dot(dir), o.start_behind_line_m, 1e-9);
  EXPECT_NEAR(std::abs(fsd::angle_diff(t.start.yaw, std::atan2(dir.y(), dir.x()))), 0.0, 1e-9);
}

TEST(TrackGenerator, TwoHundredSeedsPassTheRules) {
  const TrackGeneratorOptions o;
  int total_attempts = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    fsd::sim::TrackGeneratorStats stats;
    auto t = fsd::sim::generate_track(seed, o, &stats);
    ASSERT_TRUE(t.has_value()) << seed << ": " << t.error().to_string();
    total_attempts += stats.attempts;
    auto r = fsd::sim::check_track_rules(*t);  // default rules, independently of the options
    ASSERT_TRUE(r.has_value());
    EXPECT_TRUE(r->ok()) << "seed " << seed << "\n" << r->summary();
    EXPECT_GE(r->min_lane_width_m, 2.95);
    EXPECT_LE(r->max_cone_gap_m, 5.0 + 1e-9);
    EXPECT_LE(r->longest_straight_m, 80.0);
    EXPECT_GE(r->min_outside_diameter_m, 9.0);
    expect_structure(*t, o, seed);
  }
  EXPECT_LT(total_attempts, 200 * 20);
}

TEST(TrackGenerator, ClockwiseKeepsBlueOnTheLeft) {
  TrackGeneratorOptions o;
  o.clockwise = true;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    auto t = fsd::sim::generate_track(seed, o);
    ASSERT_TRUE(t.has_value()) << t.error().to_string();
    EXPECT_TRUE(fsd::sim::check_track_rules(*t)->ok());
    expect_structure(*t, o, seed);
  }
}

TEST(TrackGenerator, DeterministicPerSeedAndSeedsDiffer) {
  auto a = fsd::sim::generate_track(42);
  auto b = fsd::sim::generate_track(42);
  auto c = fsd::sim::generate_track(43);
  ASSERT_TRUE(a && b && c);
  for (ConeColor col : fsd::kAllConeColors) {
    ASSERT_EQ(a->count(col), b->count(col));
    for (std::size_t i = 0; i < a->count(col); ++i)
      EXPECT_EQ(a->of(col)[i].position, b->of(col)[i].position);  // bit-identical
  }
  EXPECT_EQ(a->start.x, b->start.x);
  EXPECT_EQ(a->start.yaw, b->start.yaw);
  ASSERT_EQ(a->centerline->size(), b->centerline->size());
  EXPECT_EQ(a->name, "generated-42");
  // Different seed: different layout.
  bool differs = a->count(ConeColor::blue) != c->count(ConeColor::blue);
  for (std::size_t i = 0; !differs && i < a->count(ConeColor::blue); ++i)
    differs = (a->of(ConeColor::blue)[i].position - c->of(ConeColor::blue)[i].position).norm() > 1.0;
  EXPECT_TRUE(differs);
  // 50 seeds give pairwise different lap lengths (a cheap fingerprint).
  std::vector<double> laps;
  for (std::uint64_t s = 0; s < 50; ++s)
    laps.push_back(centerline_length(*fsd::sim::generate_track(s)->centerline));
  std::sort(laps.begin(), laps.end());
  EXPECT_EQ(std::adjacent_find(laps.begin(), laps.end()), laps.end());
}

TEST(TrackGenerator, OptionsValidation) {
  std::string why;
  EXPECT_TRUE(TrackGeneratorOptions{}.valid(&why)) << why;
  auto bad = [](TrackGeneratorOptions o, const char* word) {
    std::string w;
    EXPECT_FALSE(o.valid(&w));
    EXPECT_NE(w.find(word), std::string::npos) << w;
    auto t = fsd::sim::generate_track(1, o);
    ASSERT_FALSE(t.has_value());
    EXPECT_EQ(t.error().code(), fsd::StatusCode::invalid_argument);
    EXPECT_NE(t.error().message().find(w), std::string::npos);
  };
  TrackGeneratorOptions o;
  o.min_lap_length_m = 300;
  o.max_lap_length_m = 250;
  bad(o, "lap");
  o = {};
  o.max_lap_length_m = 600;  // outside the rules
  bad(o, "rules");
  o = {};
  o.min_lane_width_m = std::numeric_limits<double>::quiet_NaN();
  bad(o, "lane");
  o = {};
  o.min_vertices = 2;
  bad(o, "vertices");
  o = {};
  o.min_turn_radius_m = 1.0;  // inner boundary radius would be negative
  bad(o, "min_turn_radius_m");
  o = {};
  o.max_attempts = 0;
  bad(o, "max_attempts");
  o = {};
  o.rules.min_lane_width_m = -3.0;
  bad(o, "rules");
}

TEST(TrackGenerator, GivesUpWithAClearErrorWhenNoCandidatePasses) {
  TrackGeneratorOptions o;
  o.rules.min_lane_width_m = 6.0;  // the generated lanes are 3-4 m wide
  o.max_attempts = 10;
  fsd::sim::TrackGeneratorStats stats;
  auto t = fsd::sim::generate_track(7, o, &stats);
  ASSERT_FALSE(t.has_value());
  EXPECT_EQ(t.error().code(), fsd::StatusCode::not_found);
  EXPECT_NE(t.error().message().find("10 attempts"), std::string::npos);
  EXPECT_EQ(stats.attempts, 10);
  EXPECT_EQ(stats.rejected_geometry + stats.rejected_clearance + stats.rejected_rules, 10);
  EXPECT_GT(stats.rejected_rules, 0);
}

}  // namespace
