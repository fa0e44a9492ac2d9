// SPDX-License-Identifier: MIT
// Track families: every suite layout generates, deterministically, and each family has
// the feature it is for, measured on the layout (not on the drawer's parameters).
#include "fsd/sim/track_families.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "fsd/sim/track_rules.hpp"

namespace fsd::sim {
namespace {

/// Distance from p to the true centerline polyline minus the lane's half width there.
double beyond_lane_m(const Track& t, const Eigen::Vector2d& p) {
  const auto& cl = *t.centerline;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < cl.size(); ++i) {
    const auto& a = cl[i];
    const auto& b = cl[(i + 1) % cl.size()];
    const Eigen::Vector2d ab(b.x - a.x, b.y - a.y), ap(p.x() - a.x, p.y() - a.y);
    const double u = std::clamp(ap.dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    best = std::min(best, (ap - u * ab).norm() - a.width_left_m);
  }
  return best;
}

Eigen::Vector2d line_centre(const Track& t) { return 0.5 * (t.timekeeping.front().a + t.timekeeping.front().b); }

TEST(TrackFamilies, TheSuiteHas200LayoutsThatAllGenerateDeterministically) {
  const auto suite = generalisation_suite();
  ASSERT_EQ(suite.size(), 200u);
  std::map<TrackFamily, int> per_family;
  for (const auto& s : suite) ++per_family[s.family];
  for (TrackFamily f : kTrackFamilies) EXPECT_EQ(per_family[f], 25) << to_string(f);
  for (std::size_t k = 0; k < 30; ++k) per_family[suite[k].family] += 100;
  for (TrackFamily f : kTrackFamilies) EXPECT_GE(per_family[f], 25 + 100 * 3) << "CI's first 30 cover " << to_string(f);
  for (const auto& s : suite) {
    auto a = generate_family_track(s.family, s.seed);
    ASSERT_TRUE(a) << s.track_argument() << ": " << a.error().message();
    auto b = generate_family_track(s.family, s.seed);
    ASSERT_TRUE(b);
    ASSERT_EQ(a->cone_count(), b->cone_count());
    for (ConeColor c : kAllConeColors)
      for (std::size_t i = 0; i < a->count(c); ++i) ASSERT_EQ(a->of(c)[i].position, b->of(c)[i].position);
    EXPECT_EQ(a->name, std::string(to_string(s.family)) + "-" + std::to_string(s.seed));
  }
  EXPECT_EQ(suite[17].track_argument(), "generated:" + std::string(to_string(suite[17].family)) + ":1002");
  EXPECT_FALSE(parse_track_family("paperclip"));
  EXPECT_EQ(*parse_track_family("hairpins"), TrackFamily::hairpins);
}

TEST(TrackFamilies, UnshuffledFamiliesMeetTheTrackRules) {
  for (TrackFamily f : {TrackFamily::classic, TrackFamily::wide, TrackFamily::sparse, TrackFamily::hairpins,
                        TrackFamily::timing_ahead, TrackFamily::stray_cones})
    for (std::uint64_t seed = 1000; seed < 1010; ++seed) {
      auto t = generate_family_track(f, seed);
      ASSERT_TRUE(t);
      auto r = check_track_rules(*t, TrackRulesOptions{});
      ASSERT_TRUE(r);
      EXPECT_TRUE(r->ok()) << t->name << ": " << (r->ok() ? "" : r->violations.front().message);
    }
}

TEST(TrackFamilies, HairpinsAreAtTheRulesMinimumAfterLongStraights) {
  for (std::uint64_t seed = 1000; seed < 1025; ++seed) {
    auto t = generate_family_track(TrackFamily::hairpins, seed);
    ASSERT_TRUE(t);
    const auto& cl = *t->centerline;
    const double half = cl.front().width_left_m;
    // Tightest centerline radius from three points 2 m apart (samples are 1 m apart; a
    // circle through samples that straddle an arc's end reads up to ~0.1 m wider).
    double min_radius = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < cl.size(); ++i) {
      const auto& a = cl[(i + cl.size() - 2) % cl.size()];
      const auto& b = cl[i];
      const auto& c = cl[(i + 2) % cl.size()];
      const double ab = std::hypot(b.x - a.x, b.y - a.y), bc = std::hypot(c.x - b.x, c.y - b.y),
                   ca = std::hypot(a.x - c.x, a.y - c.y);
      const double area2 = std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
      if (area2 > 1e-9) min_radius = std::min(min_radius, ab * bc * ca / (2.0 * area2));
    }
    // The rules' minimum (9 m outside diameter) plus the drawer's 0.1 m, unless the inner
    // boundary would come closer than 1 m to the corner's centre (lanes over 3.5 m).
    const double outside_diameter = 2.0 * (min_radius + half);
    const double expected = 2.0 * (std::max(4.5 - half, half + 1.0) + 0.1 + half);
    EXPECT_GE(outside_diameter, 9.0) << t->name;
    EXPECT_NEAR(outside_diameter, expected, 0.25) << t->name << " (half width " << half << ")";
    EXPECT_GE(t->left_length_m() + t->right_length_m(), 2 * 200.0 - 40.0) << t->name;
  }
}

TEST(TrackFamilies, StrayConesLieOutsideTheLaneInsideAndOut) {
  int total = 0, infield = 0, near = 0;
  for (std::uint64_t seed = 1000; seed < 1010; ++seed) {
    auto t = generate_family_track(TrackFamily::stray_cones, seed);
    ASSERT_TRUE(t);
    const auto& stray = t->of(ConeColor::unknown);
    EXPECT_GE(stray.size(), 40u) << t->name;
    EXPECT_LE(stray.size(), 190u) << t->name;
    // Infield: on the left of a counter-clockwise lap, i.e. inside the centerline polygon.
    const auto& cl = *t->centerline;
    for (const auto& c : stray) {
      EXPECT_GE(beyond_lane_m(*t, c.position), 1.5 - 1e-9) << t->name;
      near += beyond_lane_m(*t, c.position) < 3.0;
      bool inside = false;
      for (std::size_t i = 0, j = cl.size() - 1; i < cl.size(); j = i++)
        if ((cl[i].y > c.position.y()) != (cl[j].y > c.position.y()) &&
            c.position.x() < (cl[j].x - cl[i].x) * (c.position.y() - cl[i].y) / (cl[j].y - cl[i].y) + cl[i].x)
          inside = !inside;
      infield += inside;
      ++total;
    }
  }
  EXPECT_GT(infield, total / 5);
  EXPECT_LT(infield, total * 4 / 5);
  EXPECT_GT(near, total / 10);  // some within 3 m of a boundary
}

TEST(TrackFamilies, TimingLineLiesUpToTenMetresAheadWithOrWithoutBigOrangeCones) {
  int without_big = 0, far_ahead = 0;
  for (std::uint64_t seed = 1000; seed < 1025; ++seed) {
    auto t = generate_family_track(TrackFamily::timing_ahead, seed);
    ASSERT_TRUE(t);
    const Eigen::Vector2d fwd(std::cos(t->start.yaw), std::sin(t->start.yaw));
    const double ahead = (line_centre(*t) - t->start.translation()).dot(fwd);
    EXPECT_GE(ahead, 0.3 - 1e-9) << t->name;
    EXPECT_LE(ahead, 10.0 + 1e-9) << t->name;
    far_ahead += ahead > 6.0;
    without_big += t->count(ConeColor::orange_big) == 0;
  }
  EXPECT_GT(far_ahead, 3);
  EXPECT_GT(without_big, 5);
  EXPECT_LT(without_big, 20);
}

TEST(TrackFamilies, ShuffledListsHoldTheSameConesOutOfDrivingOrder) {
  int out_of_order = 0;
  for (std::uint64_t seed = 1000; seed < 1010; ++seed) {
    auto t = generate_family_track(TrackFamily::shuffled, seed);
    ASSERT_TRUE(t);
    // The first blue cone is the one nearest the start in a generated list; not any more.
    const auto& blue = t->of(ConeColor::blue);
    double nearest = std::numeric_limits<double>::infinity();
    std::size_t at = 0;
    for (std::size_t i = 0; i < blue.size(); ++i)
      if ((blue[i].position - t->start.translation()).norm() < nearest) {
        nearest = (blue[i].position - t->start.translation()).norm();
        at = i;
      }
    out_of_order += at > 1 && at + 2 < blue.size();
  }
  EXPECT_GE(out_of_order, 6);
}

}  // namespace
}  // namespace fsd::sim
