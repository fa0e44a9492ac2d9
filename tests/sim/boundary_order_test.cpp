// SPDX-License-Identifier: MIT
// Boundary ordering (fsd/core/boundary_order.hpp) on layouts whose true order
// is known: generated tracks (both driving directions) and hand-made paperclip
// hairpins whose legs run 1-3 m apart, their lists shuffled, rotated and
// reversed. The derived order must be the original driving order, and the
// simulator's derived centerline the same curve.
#include "fsd/core/boundary_order.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "fsd/sim/detail/rounded_path.hpp"
#include "fsd/sim/standard_layouts.hpp"
#include "fsd/sim/track_centerline.hpp"
#include "fsd/sim/track_generator.hpp"

namespace {

using fsd::ConeColor;
using fsd::Track;
using fsd::sim::detail::P2;
using fsd::sim::detail::SplitMix64;

std::vector<Eigen::Vector2d> permuted(const std::vector<Eigen::Vector2d>& pts, const std::vector<std::size_t>& order) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i : order) out.push_back(pts[i]);
  return out;
}

/// True when `got` is `want` read cyclically from some start, same direction.
bool same_cycle(const std::vector<Eigen::Vector2d>& got, const std::vector<Eigen::Vector2d>& want) {
  if (got.size() != want.size()) return false;
  if (got.empty()) return true;
  const auto it = std::find(got.begin(), got.end(), want.front());
  if (it == got.end()) return false;
  const std::size_t off = static_cast<std::size_t>(it - got.begin());
  for (std::size_t k = 0; k < want.size(); ++k)
    if (got[(off + k) % got.size()] != want[k]) return false;
  return true;
}

/// The list scrambled: kind 0 shuffled, 1 rotated by a third, 2 reversed and rotated.
template <typename T>
void scramble(std::vector<T>& v, int kind, SplitMix64& rng) {
  if (v.size() < 2) return;
  if (kind == 0) {
    for (std::size_t i = v.size() - 1; i > 0; --i)
      std::swap(v[i], v[static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(i)))]);
  } else {
    if (kind == 2) std::reverse(v.begin(), v.end());
    std::rotate(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 3), v.end());
  }
}

Track scrambled(const Track& t, int kind, std::uint64_t seed) {
  SplitMix64 rng(seed);
  Track s = t;
  scramble(s.of(ConeColor::blue), kind, rng);
  scramble(s.of(ConeColor::yellow), kind, rng);
  return s;
}

void expect_driving_order(const Track& original, const Track& scrambled_track, bool closed, const char* what) {
  const auto left = scrambled_track.positions(ConeColor::blue);
  const auto right = scrambled_track.positions(ConeColor::yellow);
  const auto order = fsd::order_boundaries(left, right, scrambled_track.start);
  const auto want_left = original.positions(ConeColor::blue);
  const auto want_right = original.positions(ConeColor::yellow);
  if (closed) {
    EXPECT_TRUE(same_cycle(permuted(left, order.left), want_left)) << what << ": left";
    EXPECT_TRUE(same_cycle(permuted(right, order.right), want_right)) << what << ": right";
  } else {
    EXPECT_EQ(permuted(left, order.left), want_left) << what << ": left";
    EXPECT_EQ(permuted(right, order.right), want_right) << what << ": right";
  }
  EXPECT_EQ(order.closed, closed) << what;
}

TEST(BoundaryOrder, GeneratedTracksInEitherDirectionShuffledRotatedOrReversed) {
  for (bool clockwise : {false, true}) {
    fsd::sim::TrackGeneratorOptions o;
    o.clockwise = clockwise;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      const auto t = fsd::sim::generate_track(seed, o);
      ASSERT_TRUE(t) << t.error().to_string();
      for (int kind = 0; kind < 3; ++kind) {
        const std::string what = "seed " + std::to_string(seed) + (clockwise ? " cw" : " ccw") + " kind " +
                                 std::to_string(kind);
        expect_driving_order(*t, scrambled(*t, kind, seed + 17), true, what.c_str());
      }
    }
  }
}

TEST(BoundaryOrder, DerivedCenterlineDoesNotDependOnListOrder) {
  for (bool clockwise : {false, true})
    for (std::uint64_t seed = 0; seed < 60; ++seed) {
      fsd::sim::TrackGeneratorOptions o;
      o.clockwise = clockwise;
      auto t = fsd::sim::generate_track(seed, o);
      ASSERT_TRUE(t);
      t->centerline.reset();
      const auto want = fsd::sim::centerline_from_cones(*t);
      ASSERT_TRUE(want);
      for (int kind = 0; kind < 3; ++kind) {
        const auto got = fsd::sim::centerline_from_cones(scrambled(*t, kind, seed));
        ASSERT_TRUE(got) << got.error().to_string();
        ASSERT_EQ(got->size(), want->size()) << "seed " << seed << " kind " << kind;
        for (std::size_t i = 0; i < want->size(); ++i)
          ASSERT_TRUE((*got)[i].x == (*want)[i].x && (*got)[i].y == (*want)[i].y &&
                      (*got)[i].width_left_m == (*want)[i].width_left_m)
              << "seed " << seed << " kind " << kind << " point " << i;
      }
    }
}

/// Paperclip: two 80 m straights joined by hairpins of the rules' smallest
/// outside diameter (9 m); with lane w the legs' inner boundaries are 9 - 2 w
/// apart (3 m for w = 3, 1 m for w = 4), closer than the 5 m cone spacing.
/// `stagger`: the yellow cones are shifted half a spacing along the straights.
Track paperclip(double lane, bool stagger) {
  const double r = 4.5 - 0.5 * lane;  // lane-centre radius of the hairpins
  const double length = 80.0;
  auto path = fsd::sim::detail::make_rounded_polygon({{0, 0}, {length + 2 * r, 0}, {length + 2 * r, 2 * r}, {0, 2 * r}},
                                                     {r, r, r, r});
  EXPECT_TRUE(path.has_value());
  Track t;
  t.closed = true;
  if (!path) return t;
  for (double lat : {0.5 * lane, -0.5 * lane}) {
    auto p = *path;
    if (stagger && lat < 0) {  // start the yellow side 2.5 m further along
      p.pieces.front().start = p.pieces.front().point_at(2.5);
      p.pieces.front().length_m -= 2.5;
      auto last = p.pieces.front();
      last.start = path->pieces.front().start;
      last.length_m = 2.5;
      p.pieces.push_back(last);
    }
    for (const P2& c : fsd::sim::detail::place_cones(p, lat, 5.0, 1.5, 0.5, true))
      t.add(fsd::sim::detail::make_cone(c, lat > 0 ? ConeColor::blue : ConeColor::yellow));
  }
  const auto& s = path->pieces.front();
  t.start = fsd::Pose2d{s.start.x + 1.0, s.start.y, s.heading_rad};
  return t;
}

TEST(BoundaryOrder, PaperclipHairpinsWhoseLegsRunOneToThreeMetresApart) {
  for (double lane : {3.0, 3.5, 4.0})
    for (bool stagger : {false, true}) {
      const Track t = paperclip(lane, stagger);
      // The premise: across the infield the other leg's blue cones are nearer
      // than the next blue cone along the lane.
      const auto blue = t.positions(ConeColor::blue);
      ASSERT_GT(blue.size(), 20u);
      double across = std::numeric_limits<double>::infinity();
      for (const auto& b : blue)  // the blue cones of the other leg
        if (b.y() > blue[1].y() + 0.5) across = std::min(across, (b - blue[1]).norm());
      EXPECT_LT(across, 4.0) << "lane " << lane;
      for (int kind = 0; kind < 3; ++kind)
        for (std::uint64_t seed : {1u, 2u, 3u}) {
          const std::string what = "lane " + std::to_string(lane) + (stagger ? " staggered" : "") + " kind " +
                                   std::to_string(kind) + " seed " + std::to_string(seed);
          expect_driving_order(t, scrambled(t, kind, seed), true, what.c_str());
        }
    }
}

TEST(BoundaryOrder, OpenAccelerationLayoutShuffledOrRotated) {
  const auto t = fsd::sim::acceleration_layout();
  ASSERT_TRUE(t);
  for (int kind = 0; kind < 2; ++kind) expect_driving_order(*t, scrambled(*t, kind, 5), false, "acceleration");
}

TEST(BoundaryOrder, OneBoundaryAloneIsWalkedFromTheStart) {
  Track t = *fsd::sim::acceleration_layout();
  t.of(ConeColor::yellow).clear();
  Track s = scrambled(t, 0, 9);
  const auto order = fsd::order_boundaries(s.positions(ConeColor::blue), {}, s.start);
  EXPECT_EQ(permuted(s.positions(ConeColor::blue), order.left), t.positions(ConeColor::blue));
  EXPECT_TRUE(order.right.empty());
}

TEST(BoundaryOrder, OrderTrackKeepsAListInDrivingOrderAndReordersAShuffledOne) {
  const auto t = fsd::sim::generate_track(3);
  ASSERT_TRUE(t);
  Track rotated = scrambled(*t, 1, 0);  // a closed lap may start anywhere
  const auto kept = fsd::order_track(rotated);
  EXPECT_FALSE(kept.left_reordered);
  EXPECT_FALSE(kept.right_reordered);
  EXPECT_EQ(kept.track.positions(ConeColor::blue), rotated.positions(ConeColor::blue));
  const auto fixed = fsd::order_track(scrambled(*t, 0, 4));
  EXPECT_TRUE(fixed.left_reordered);
  EXPECT_TRUE(fixed.right_reordered);
  EXPECT_TRUE(same_cycle(fixed.track.positions(ConeColor::blue), t->positions(ConeColor::blue)));
  EXPECT_TRUE(fixed.lane_closed);
}

TEST(BoundaryOrder, EveryConeListedTwiceIsMergedAndStillCloses) {
  auto t = fsd::sim::generate_track(8);
  ASSERT_TRUE(t);
  Track twice = *t;
  for (ConeColor c : {ConeColor::blue, ConeColor::yellow, ConeColor::orange_big}) {
    auto& v = twice.of(c);
    const auto copy = v;
    v.insert(v.end(), copy.begin(), copy.end());
  }
  const auto o = fsd::order_track(twice);
  EXPECT_EQ(o.duplicates_merged, t->count(ConeColor::blue) + t->count(ConeColor::yellow) + 4);
  EXPECT_EQ(o.track.positions(ConeColor::blue), t->positions(ConeColor::blue));
  EXPECT_TRUE(o.lane_closed);
}

}  // namespace
