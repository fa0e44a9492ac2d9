// SPDX-License-Identifier: MIT
// The simulator's scenario set-up on absurd geometry (issue 41 item 1): every
// input that crashed or ran away (all cones of a side at one point, a ring and
// a point, coordinates of 1.682e9 and 1e308, 100 000 cones) is refused with the
// rule that it breaks, for trackdrive and acceleration alike; plausible input
// that used to confuse it (every cone listed twice, boundary lists out of
// order) gives the same scenario as the clean track (issue 35 item 1).
#include "fsd/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fsd/io/track_io.hpp"
#include "fsd/sim/track_generator.hpp"

namespace {

using fsd::ConeColor;
using fsd::Track;
using fsd::sim::Discipline;

Track fsg19() { return *fsd::io::builtin_track("FSG19"); }

void expect_refused(const Track& t, Discipline d, const std::string& rule) {
  const auto sc = fsd::sim::make_scenario(t, d, fsd::VehicleParams{});
  ASSERT_FALSE(sc) << "accepted, expected " << rule;
  EXPECT_EQ(sc.error().code(), fsd::StatusCode::invalid_argument);
  EXPECT_NE(sc.error().message().find("track '" + t.name + "': " + rule + ": "), std::string::npos)
      << sc.error().message();
}

TEST(ScenarioGeometry, AllConesOfASideAtOnePointAreRefused) {
  Track t = fsg19();
  for (auto& c : t.of(ConeColor::blue)) c.position = {5.0, 5.0};
  for (auto& c : t.of(ConeColor::yellow)) c.position = {10.0, -3.0};
  for (Discipline d : {Discipline::trackdrive, Discipline::acceleration, Discipline::autocross})
    expect_refused(t, d, "distinct_points");
}

TEST(ScenarioGeometry, ARingAndAPointAreRefused) {
  Track t = fsg19();
  for (auto& c : t.of(ConeColor::yellow)) c.position = {10.0, -3.0};
  expect_refused(t, Discipline::trackdrive, "distinct_points");
  expect_refused(t, Discipline::acceleration, "distinct_points");
}

TEST(ScenarioGeometry, HugeCoordinatesAreRefusedBeforeAnythingIsAllocated) {
  for (double v : {1682000000.0, 1e308, -3e4}) {
    Track t = fsg19();
    t.of(ConeColor::blue)[10].position.x() = v;
    expect_refused(t, Discipline::trackdrive, "extent");
    expect_refused(t, Discipline::acceleration, "extent");
  }
  Track t = fsg19();
  t.start.x = std::nan("");
  expect_refused(t, Discipline::trackdrive, "finite");
}

TEST(ScenarioGeometry, AConeFarFromItsBoundaryIsASegmentLengthError) {
  Track t = fsg19();
  t.of(ConeColor::blue)[10].position = {4000.0, -3000.0};  // inside the extent, 5 km off the track
  expect_refused(t, Discipline::trackdrive, "segment_length");
}

TEST(ScenarioGeometry, TooManyConesForTheSimulator) {
  Track t;
  t.name = "many";
  t.closed = true;
  for (int i = 0; i < 50'000; ++i)
    for (auto [color, r] : {std::pair{ConeColor::blue, 7998.0}, std::pair{ConeColor::yellow, 8002.0}}) {
      fsd::Coned c;
      c.color = color;
      const double a = 2.0 * 3.141592653589793 * i / 50'000;
      c.position = {r * std::cos(a), r * std::sin(a)};
      t.add(c);
    }
  expect_refused(t, Discipline::trackdrive, "cone_count");
  // Within a larger cone limit it is the 50 km lap that is refused.
  fsd::sim::ScenarioOptions o;
  o.geometry.max_cones = 200'000;
  const auto sc = fsd::sim::make_scenario(t, Discipline::trackdrive, fsd::VehicleParams{}, o);
  ASSERT_FALSE(sc);
  EXPECT_NE(sc.error().message().find("path_length: left (blue) boundary is 50"), std::string::npos)
      << sc.error().message();
}

TEST(ScenarioGeometry, EveryConeListedTwiceGivesTheSameScenario) {
  const Track t = fsg19();
  Track twice = t;
  for (auto& list : twice.cones) {
    const auto copy = list;
    list.insert(list.end(), copy.begin(), copy.end());
  }
  const auto a = fsd::sim::make_scenario(t, Discipline::trackdrive, fsd::VehicleParams{});
  const auto b = fsd::sim::make_scenario(twice, Discipline::trackdrive, fsd::VehicleParams{});
  ASSERT_TRUE(a) << a.error().message();
  ASSERT_TRUE(b) << b.error().message();
  EXPECT_EQ(b->track.cone_count(), a->track.cone_count());
  EXPECT_EQ(a->path->length_m(), b->path->length_m());
  EXPECT_EQ(a->timing[0].s_m, b->timing[0].s_m);
}

TEST(ScenarioGeometry, BoundaryListsOutOfOrderGiveTheSameReferenceAndLapLine) {
  for (std::uint64_t seed : {1u, 4u, 9u}) {
    auto t = fsd::sim::generate_track(seed);
    ASSERT_TRUE(t);
    t->centerline.reset();  // the simulator derives it from the cones
    Track shuffled = *t;
    fsd::sim::detail::SplitMix64 rng(seed);
    for (ConeColor c : {ConeColor::blue, ConeColor::yellow}) {
      auto& v = shuffled.of(c);
      for (std::size_t i = v.size() - 1; i > 0; --i)
        std::swap(v[i], v[static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(i)))]);
    }
    const auto a = fsd::sim::make_scenario(*t, Discipline::trackdrive, fsd::VehicleParams{});
    const auto b = fsd::sim::make_scenario(shuffled, Discipline::trackdrive, fsd::VehicleParams{});
    ASSERT_TRUE(a && b);
    EXPECT_NEAR(a->path->length_m(), b->path->length_m(), 1e-3 * a->path->length_m()) << seed;
    // The lap line (the timekeeping line) crosses the reference at the same place.
    const Eigen::Vector2d la = a->path->point_at(a->timing[0].s_m), lb = b->path->point_at(b->timing[0].s_m);
    EXPECT_LT((la - lb).norm(), 0.05) << seed;
    // ...and the reference closes the lap: its end meets its start.
    EXPECT_LT((b->path->point_at(0.0) - b->path->point_at(b->path->length_m() - 1e-6)).norm(), 0.6) << seed;
  }
}

}  // namespace
