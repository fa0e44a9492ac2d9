// SPDX-License-Identifier: MIT
// Track rules checker: accepts the upstream competition layouts and exact
// rule-abiding layouts, rejects one hand-made violation per rule with the
// right rule id and the measured value.
#include "fsd/sim/track_rules.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "fsd/io/track_io.hpp"
#include "fsd/sim/detail/rounded_path.hpp"

namespace {

using fsd::ConeColor;
using fsd::Track;
using fsd::sim::TrackRule;
using fsd::sim::TrackRulesOptions;
using fsd::sim::TrackRulesReport;
using fsd::sim::detail::P2;
constexpr double kPi = std::numbers::pi;

std::filesystem::path data_dir() {
  const char* env = std::getenv("FSD_DATA_DIR");
  return env ? std::filesystem::path(env) : std::filesystem::path("data");
}

/// A closed layout from a rounded polygon, cones exactly on the offset curves.
Track rounded_track(const std::vector<P2>& poly, const std::vector<double>& radii, double width,
                    double straight_spacing = 4.0, double turn_spacing = 2.5) {
  auto path = fsd::sim::detail::make_rounded_polygon(poly, radii);
  EXPECT_TRUE(path.has_value());
  Track t;
  t.closed = true;
  if (!path) return t;
  for (double lat : {0.5 * width, -0.5 * width})
    for (const P2& p : fsd::sim::detail::place_cones(*path, lat, straight_spacing, turn_spacing,
                                                     0.5, true))
      t.add(fsd::sim::detail::make_cone(p, lat > 0 ? ConeColor::blue : ConeColor::yellow));
  const auto& s = path->pieces.front();
  t.start = fsd::Pose2d{s.start.x, s.start.y, s.heading_rad};
  return t;
}

std::vector<P2> rect(double w, double h) { return {{0, 0}, {w, 0}, {w, h}, {0, h}}; }

/// Counter-clockwise 80 x 45 m rounded rectangle, corner radius 10 m, lane 3.5 m:
/// lap 250 - 80 + 20 pi = 232.8 m, straights 60 and 25 m, turn diameter 20 m.
Track valid_track(double width = 3.5) { return rounded_track(rect(80, 45), {10, 10, 10, 10}, width); }

TrackRulesReport check(const Track& t, const TrackRulesOptions& o = {}) {
  auto r = fsd::sim::check_track_rules(t, o);
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().to_string());
  return r ? *r : TrackRulesReport{};
}

/// Expects exactly the listed rules to be violated.
void expect_only(const TrackRulesReport& r, std::initializer_list<TrackRule> rules) {
  for (std::size_t k = 0; k < fsd::sim::kTrackRuleCount; ++k) {
    const auto rule = static_cast<TrackRule>(k);
    const bool wanted = std::find(rules.begin(), rules.end(), rule) != rules.end();
    EXPECT_EQ(r.has(rule), wanted) << fsd::sim::to_string(rule) << "\n" << r.summary();
  }
  for (const auto& v : r.violations)
    EXPECT_NE(v.message.find(std::string(fsd::sim::to_string(v.rule))), std::string::npos)
        << v.message;
}

TEST(TrackRules, ExactValidLayoutPassesWithExactMeasurements) {
  const auto r = check(valid_track());
  EXPECT_TRUE(r.ok()) << r.summary();
  // Boundaries are polygons inscribed in arcs: lap within 0.5 % of 250 - 80 + 20 pi.
  EXPECT_NEAR(r.lap_length_m, 250.0 - 80.0 + 20.0 * kPi, 0.005 * 232.8);
  EXPECT_NEAR(r.min_lane_width_m, 3.5, 0.05);
  EXPECT_LE(r.max_cone_gap_m, 4.0 + 1e-9);
  EXPECT_NEAR(r.longest_straight_m, 60.0, 4.0);  // +- one cone gap
  // Outer boundary radius 11.75 m.
  EXPECT_NEAR(r.min_outside_diameter_m, 23.5, 1.5);
}

TEST(TrackRules, UpstreamCompetitionLayoutsPass) {
  for (const char* rel : {"tracks/pacsim/FSG19.yaml", "tracks/eufs_sim/comp_2021.csv",
                          "tracks/track_database/fsds_competition_1_cones.csv"}) {
    auto track = fsd::io::read_track(data_dir() / rel);
    ASSERT_TRUE(track.has_value()) << track.error().to_string();
    const auto r = check(*track);
    EXPECT_TRUE(r.ok()) << rel << "\n" << r.summary();
    EXPECT_GE(r.lap_length_m, 200.0) << rel;
    EXPECT_LE(r.lap_length_m, 500.0) << rel;
    EXPECT_GE(r.min_lane_width_m, 2.9) << rel;
  }
}

TEST(TrackRules, BoundaryOrderDoesNotMatter) {
  Track t = valid_track();
  std::reverse(t.of(ConeColor::blue).begin(), t.of(ConeColor::blue).end());
  EXPECT_TRUE(check(t).ok()) << check(t).summary();
  std::reverse(t.of(ConeColor::yellow).begin(), t.of(ConeColor::yellow).end());
  EXPECT_TRUE(check(t).ok()) << check(t).summary();
  // Different starting cones per side.
  auto& y = t.of(ConeColor::yellow);
  std::rotate(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(y.size() / 3), y.end());
  EXPECT_TRUE(check(t).ok()) << check(t).summary();
}

TEST(TrackRules, NarrowLane) {
  const auto r = check(valid_track(2.5));
  expect_only(r, {TrackRule::lane_width});
  EXPECT_NEAR(r.min_lane_width_m, 2.5, 0.05);
  for (const auto& v : r.violations) {
    EXPECT_NEAR(v.measured, 2.5, 0.05);
    EXPECT_DOUBLE_EQ(v.limit, 2.9);
  }
}

TEST(TrackRules, TooLongStraight) {
  // 120 x 30 m, radius 10 m: straights 100 m and 10 m, lap 282.8 m.
  const auto r = check(rounded_track(rect(120, 30), {10, 10, 10, 10}, 3.5));
  expect_only(r, {TrackRule::straight_length});
  EXPECT_NEAR(r.longest_straight_m, 100.0, 4.0);
  EXPECT_EQ(r.violations.front().limit, 80.0);
}

TEST(TrackRules, TooTightHairpin) {
  // One corner with lane-centre radius 2 m: outer boundary radius 3.75 m.
  const auto r = check(rounded_track(rect(80, 45), {10, 10, 2, 10}, 3.5));
  expect_only(r, {TrackRule::hairpin_diameter});
  ASSERT_FALSE(r.violations.empty());
  const auto& v = r.violations.front();
  EXPECT_LT(v.measured, 9.0);
  EXPECT_GT(v.measured, 7.5);
  EXPECT_NEAR(v.location.x(), 78.0, 4.0);  // the corner at (80, 45)
  EXPECT_NEAR(v.location.y(), 43.0, 4.0);
}

TEST(TrackRules, TooWideConstantTurn) {
  // Stadium: straights 40 m, semicircles of lane-centre radius 30 m (diameter 60 m).
  const auto r = check(rounded_track(rect(100, 60), {30, 30, 30, 30}, 3.5));
  expect_only(r, {TrackRule::constant_turn_diameter});
  for (const auto& v : r.violations) EXPECT_NEAR(v.measured, 60.0, 1.0);
}

TEST(TrackRules, TooShortLap) {
  // 40 x 25 m, radius 8 m: lap 130 - 64 + 16 pi = 116.3 m.
  const auto r = check(rounded_track(rect(40, 25), {8, 8, 8, 8}, 3.5));
  expect_only(r, {TrackRule::lap_length});
  EXPECT_NEAR(r.lap_length_m, 130.0 - 64.0 + 16.0 * kPi, 1.0);
  EXPECT_EQ(r.violations.front().limit, 200.0);
}

TEST(TrackRules, TooLongLap) {
  const auto r = check(rounded_track(rect(160, 110), {15, 15, 15, 15}, 3.5),
                       TrackRulesOptions{.max_straight_m = 200.0});
  expect_only(r, {TrackRule::lap_length});
  EXPECT_GT(r.lap_length_m, 500.0);
}

TEST(TrackRules, OpenLoop) {
  Track t = valid_track();
  t.closed = false;
  expect_only(check(t), {TrackRule::closed_loop});
  // Flagged closed but one boundary is a "C": its closing segment is long.
  Track c = valid_track();
  auto& blue = c.of(ConeColor::blue);
  blue.erase(blue.end() - 6, blue.end());
  const auto r = check(c);
  EXPECT_TRUE(r.has(TrackRule::closed_loop)) << r.summary();
  EXPECT_FALSE(r.has(TrackRule::cone_gap)) << r.summary();
}

TEST(TrackRules, SelfCrossingFigureEight) {
  const auto r = check(rounded_track({{0, 0}, {80, 50}, {80, 0}, {0, 50}}, {8, 8, 8, 8}, 3.5));
  EXPECT_TRUE(r.has(TrackRule::self_intersection)) << r.summary();
  EXPECT_TRUE(r.has(TrackRule::boundaries_cross)) << r.summary();
  // The crossing is at the centre of the bow tie.
  for (const auto& v : r.violations)
    if (v.rule == TrackRule::self_intersection) {
      EXPECT_NEAR(v.location.x(), 40.0, 4.0);
      EXPECT_NEAR(v.location.y(), 25.0, 4.0);
    }
}

TEST(TrackRules, BoundariesCross) {
  Track t = valid_track();
  // Move one yellow cone on the bottom straight (y = -1.75) across the blue line (y = +1.75).
  auto& y = t.of(ConeColor::yellow);
  auto it = std::find_if(y.begin(), y.end(), [](const fsd::Coned& c) {
    return std::abs(c.position.x() - 40.0) < 2.5 && c.position.y() < 0.0;
  });
  ASSERT_NE(it, y.end());
  it->position.y() = 3.0;
  const auto r = check(t);
  EXPECT_TRUE(r.has(TrackRule::boundaries_cross)) << r.summary();
  EXPECT_FALSE(r.has(TrackRule::self_intersection)) << r.summary();
}

TEST(TrackRules, BigConeGap) {
  Track t = valid_track();
  auto& blue = t.of(ConeColor::blue);
  // Remove two consecutive cones from the middle of the bottom straight.
  auto it = std::find_if(blue.begin(), blue.end(), [](const fsd::Coned& c) {
    return c.position.x() > 35.0 && c.position.x() < 45.0 && c.position.y() < 10.0;
  });
  ASSERT_NE(it, blue.end());
  const double x0 = std::prev(it)->position.x();
  it = blue.erase(it, it + 2);
  const double gap = it->position.x() - x0;
  const auto r = check(t);
  expect_only(r, {TrackRule::cone_gap});
  EXPECT_NEAR(r.max_cone_gap_m, gap, 1e-9);
  EXPECT_NEAR(r.violations.front().location.x(), 0.5 * (x0 + it->position.x()), 1e-9);
  // Orange cones in the gap bridge it (start line cones).
  for (double f : {1.0 / 3.0, 2.0 / 3.0}) {
    fsd::Coned o;
    o.color = ConeColor::orange_big;
    o.position = Eigen::Vector2d(x0 + f * gap, 1.75);
    t.add(o);
  }
  EXPECT_TRUE(check(t).ok()) << check(t).summary();
}

TEST(TrackRules, MissingBoundaryAndInvalidValues) {
  Track t = valid_track();
  t.of(ConeColor::yellow).clear();
  expect_only(check(t), {TrackRule::missing_boundary});
  Track n = valid_track();
  n.of(ConeColor::blue)[3].position.x() = std::numeric_limits<double>::quiet_NaN();
  const auto r = check(n);
  expect_only(r, {TrackRule::invalid_value});
  EXPECT_NE(r.summary().find("blue"), std::string::npos);
  EXPECT_FALSE(check(Track{}).ok());
}

TEST(TrackRules, Slalom) {
  std::vector<Eigen::Vector2d> ok;
  for (int i = 0; i < 6; ++i) ok.emplace_back(10.0 * i, 0.5 * i);  // in a line, 10.01 m apart
  auto r = fsd::sim::check_slalom(ok);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->ok()) << r->summary();
  std::vector<Eigen::Vector2d> dense;
  for (int i = 0; i < 6; ++i) dense.emplace_back(5.0 * i, 0.0);
  r = fsd::sim::check_slalom(dense);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->count(TrackRule::slalom_spacing), 5u);
  EXPECT_DOUBLE_EQ(r->violations.front().measured, 5.0);
  std::vector<Eigen::Vector2d> wide{{0, 0}, {13, 0}};
  r = fsd::sim::check_slalom(wide);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->has(TrackRule::slalom_spacing));
  auto bent = ok;
  bent[3].y() += 2.0;
  r = fsd::sim::check_slalom(bent);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->has(TrackRule::slalom_spacing));
  EXPECT_FALSE(fsd::sim::check_slalom({Eigen::Vector2d(0, 0)}).has_value());
}

TEST(TrackRules, OptionsValidation) {
  std::string why;
  EXPECT_TRUE(TrackRulesOptions{}.valid(&why)) << why;
  auto bad = [](TrackRulesOptions o) {
    std::string w;
    EXPECT_FALSE(o.valid(&w));
    EXPECT_FALSE(w.empty());
    auto r = fsd::sim::check_track_rules(Track{}, o);
    EXPECT_FALSE(r.has_value());
    if (!r) {
      EXPECT_EQ(r.error().code(), fsd::StatusCode::invalid_argument);
      EXPECT_NE(r.error().message().find(w), std::string::npos);
    }
    return w;
  };
  EXPECT_NE(bad({.min_lane_width_m = -1.0}).find("min_lane_width_m"), std::string::npos);
  EXPECT_NE(bad({.max_cone_gap_m = std::numeric_limits<double>::quiet_NaN()}).find("gap"),
            std::string::npos);
  EXPECT_NE(bad({.min_lap_length_m = 600.0}).find("lap"), std::string::npos);
  bad({.lane_width_tolerance_m = 5.0});
  bad({.constant_turn_min_sweep_rad = 0.0});
  bad({.min_hairpin_outside_diameter_m = 60.0});
  bad({.min_slalom_spacing_m = 13.0});
  bad({.lane_width_window_fraction = 0.9});
  bad({.min_boundary_cones = 1});
  bad({.straight_curvature_window_m = 0.0});
}

}  // namespace
