// SPDX-License-Identifier: MIT
#include "fsd/slam/shared_cone_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "fsd/slam/naive_cone_map.hpp"
#include "fsd/slam/slam_random.hpp"

namespace {
using namespace fsd::slam;

Landmark at(double x, double y, std::uint32_t tag) {
  Landmark l;
  l.mean = {x, y};
  l.covariance = Eigen::Matrix2d::Identity() * 0.01;
  l.tag = tag;
  return l;
}

template <typename Map>
std::set<std::uint32_t> box_tags(const Map& m, typename Map::Handle h, Eigen::Vector2d lo, Eigen::Vector2d hi) {
  std::set<std::uint32_t> t;
  m.for_each_in_box(h, lo, hi, [&](LandmarkId, const Landmark& l) { t.insert(l.tag); });
  return t;
}

TEST(SharedConeMap, BoxQueriesMatchBruteForce) {
  SharedConeMap m(4.0);
  SharedConeMap::Handle h = m.empty();
  SlamRandom rng(3);
  std::vector<Landmark> all;
  for (std::uint32_t i = 0; i < 600; ++i) {
    Landmark l = at(rng.uniform(-100, 100), rng.uniform(-80, 80), i);
    if (m.insert(h, l)) all.push_back(l);
  }
  EXPECT_EQ(m.size(h), all.size());
  EXPECT_GT(all.size(), 550u);  // a few cells overflow (8 per 4 m cell)
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector2d c(rng.uniform(-100, 100), rng.uniform(-80, 80));
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(rng.uniform(0.5, 20));
    std::set<std::uint32_t> expect;
    for (const auto& l : all)
      if ((l.mean.array() >= (c - r).array()).all() && (l.mean.array() <= (c + r).array()).all()) expect.insert(l.tag);
    EXPECT_EQ(box_tags(m, h, c - r, c + r), expect);
  }
  std::size_t n = 0;
  m.for_each(h, [&](LandmarkId, const Landmark&) { ++n; });
  EXPECT_EQ(n, all.size());
  m.release(h);
  EXPECT_EQ(m.live_inner_nodes(), 0u);
  EXPECT_EQ(m.live_leaves(), 0u);
}

TEST(SharedConeMap, AliasedFarCellsAreFilteredByPosition) {
  SharedConeMap m(4.0);
  auto h = m.empty();
  ASSERT_TRUE(m.insert(h, at(1.0, 1.0, 1)));
  ASSERT_TRUE(m.insert(h, at(1.0 + 256.0, 1.0, 2)));  // same grid cell, 256 m away
  EXPECT_EQ(box_tags(m, h, {0, 0}, {2, 2}), (std::set<std::uint32_t>{1}));
  EXPECT_EQ(box_tags(m, h, {256, 0}, {258, 2}), (std::set<std::uint32_t>{2}));
  m.release(h);
}

TEST(SharedConeMap, CopyOnWriteIsolatesSharers) {
  SharedConeMap m(4.0);
  auto a = m.empty();
  for (std::uint32_t i = 0; i < 100; ++i) ASSERT_TRUE(m.insert(a, at(i * 3.0, 0.5 * i, i)));
  const std::size_t inner = m.live_inner_nodes(), leaves = m.live_leaves();
  auto b = m.share(a);
  EXPECT_EQ(m.live_leaves(), leaves);  // sharing copies nothing
  LandmarkId id{};
  m.for_each_in_box(b, {29, 4}, {31, 6}, [&](LandmarkId i, const Landmark&) { id = i; });
  Landmark* l = m.mutate(b, id);
  ASSERT_NE(l, nullptr);
  l->mean.x() += 0.25;
  // One path (3 inner nodes + 1 leaf) was copied, not the map.
  EXPECT_EQ(m.live_inner_nodes(), inner + 3);
  EXPECT_EQ(m.live_leaves(), leaves + 1);
  EXPECT_DOUBLE_EQ(m.find(a, id)->mean.x(), 30.0);
  EXPECT_DOUBLE_EQ(m.find(b, id)->mean.x(), 30.25);
  m.erase(b, id);
  EXPECT_EQ(m.size(b), 99u);
  EXPECT_EQ(m.size(a), 100u);
  ASSERT_TRUE(m.insert(b, at(-50, -50, 999)));
  EXPECT_TRUE(box_tags(m, a, {-51, -51}, {-49, -49}).empty());
  EXPECT_EQ(box_tags(m, b, {-51, -51}, {-49, -49}).size(), 1u);
  m.release(a);
  m.release(b);
  EXPECT_EQ(m.live_inner_nodes(), 0u);
  EXPECT_EQ(m.live_leaves(), 0u);
}

TEST(SharedConeMap, FullCellRejectsAndRehomeMovesAcrossCells) {
  SharedConeMap m(4.0);
  auto h = m.empty();
  for (int i = 0; i < SharedConeMap::kCellCapacity; ++i) ASSERT_TRUE(m.insert(h, at(0.1 + 0.4 * i, 0.1, i)));
  EXPECT_FALSE(m.insert(h, at(3.9, 3.9, 100)));
  LandmarkId id{};
  m.for_each_in_box(h, {0, 0}, {0.2, 0.2}, [&](LandmarkId i, const Landmark&) { id = i; });
  m.mutate(h, id)->mean = Eigen::Vector2d(-0.5, 0.1);  // drifted into the neighbouring cell
  const LandmarkId moved = m.rehome(h, id);
  EXPECT_NE(moved.cell, id.cell);
  EXPECT_EQ(box_tags(m, h, {-1, 0}, {-0.1, 1}), (std::set<std::uint32_t>{0}));
  EXPECT_TRUE(m.insert(h, at(3.9, 3.9, 100)));  // a slot was freed
  m.release(h);
}

TEST(SharedConeMap, EditBoxCopiesOnlyCellsThatChange) {
  SharedConeMap m(4.0);
  auto a = m.empty();
  for (std::uint32_t i = 0; i < 40; ++i) ASSERT_TRUE(m.insert(a, at(i * 4.0 + 1.0, 1.0, i)));
  auto b = m.share(a);
  const std::size_t leaves = m.live_leaves();
  // Delete odd tags in x < 40: 5 cones, 5 cells.
  m.edit_box(b, {0, 0}, {40, 2}, [](const Landmark& l) { return l.tag % 2 == 1; }, [](Landmark&) { return false; });
  EXPECT_EQ(m.size(b), 35u);
  EXPECT_EQ(m.size(a), 40u);
  EXPECT_EQ(m.live_leaves(), leaves + 5);
  m.release(a);
  m.release(b);
}

TEST(SharedConeMap, EditBoxEditsAndDeletesExactlyTheMarkedCones) {
  // One full cell: need() marks the even tags; edit() deletes tags 0 and 6
  // (slots that the last cone then fills) and counts a miss on 2 and 4.
  SharedConeMap m(4.0);
  auto a = m.empty();
  for (std::uint32_t i = 0; i < SharedConeMap::kCellCapacity; ++i) ASSERT_TRUE(m.insert(a, at(0.5 + 0.4 * i, 1.0, i)));
  auto b = m.share(a);
  int needs = 0;
  m.edit_box(
      b, {0, 0}, {4, 4},
      [&](const Landmark& l) {
        ++needs;
        return l.tag % 2 == 0;
      },
      [](Landmark& l) {
        ++l.n_missed;
        return l.tag != 0 && l.tag != 6;
      });
  EXPECT_EQ(needs, 8);  // once per cone, although the cell was copied in between
  std::map<std::uint32_t, int> missed;
  m.for_each(b, [&](LandmarkId, const Landmark& l) { missed[l.tag] = l.n_missed; });
  const std::map<std::uint32_t, int> want{{1, 0}, {2, 1}, {3, 0}, {4, 1}, {5, 0}, {7, 0}};
  EXPECT_EQ(missed, want);
  EXPECT_EQ(m.size(b), 6u);
  int untouched = 0;
  m.for_each(a, [&](LandmarkId, const Landmark& l) { untouched += l.n_missed == 0; });
  EXPECT_EQ(untouched, 8);
  m.release(a);
  m.release(b);
}

TEST(NaiveConeMap, SameSemanticsAsShared) {
  NaiveConeMap n;
  n.reserve(4, 100);
  SharedConeMap s;
  auto hn = n.empty();
  auto hs = s.empty();
  SlamRandom rng(5);
  for (std::uint32_t i = 0; i < 80; ++i) {
    const Landmark l = at(rng.uniform(-30, 30), rng.uniform(-30, 30), i);
    ASSERT_TRUE(n.insert(hn, l));
    ASSERT_TRUE(s.insert(hs, l));
  }
  EXPECT_EQ(box_tags(n, hn, {-10, -10}, {10, 5}), box_tags(s, hs, {-10, -10}, {10, 5}));
  auto cn = n.share(hn);
  n.edit_box(cn, {-30, -30}, {0, 30}, [](const Landmark&) { return true; }, [](Landmark&) { return false; });
  EXPECT_LT(n.size(cn), n.size(hn));
  EXPECT_EQ(n.size(hn), 80u);
  n.release(hn);
  n.release(cn);
  s.release(hs);
}

}  // namespace
