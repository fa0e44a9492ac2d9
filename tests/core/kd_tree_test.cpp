// SPDX-License-Identifier: MIT
// KdTree2d against brute force: nearest, nearest_except and radius queries on
// random, clustered and coincident points, before and after removals.
#include "fsd/core/kd_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

namespace {

using fsd::KdTree2d;

std::vector<Eigen::Vector2d> random_points(std::size_t n, std::uint32_t seed, double spread) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Eigen::Vector2d> p;
  for (std::size_t i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng));
  return p;
}

double brute_nearest(const std::vector<Eigen::Vector2d>& pts, const std::vector<char>& present,
                     const Eigen::Vector2d& q, std::size_t skip) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (present[i] && i != skip) best = std::min(best, (pts[i] - q).squaredNorm());
  return best;
}

void expect_matches_brute_force(std::vector<Eigen::Vector2d> pts, std::uint32_t seed) {
  KdTree2d tree(pts);
  std::vector<char> present(pts.size(), 1);
  std::mt19937 rng(seed);
  const auto queries = random_points(200, seed + 1, 60.0);
  for (int round = 0; round < 3; ++round) {
    for (const auto& q : queries) {
      double d2 = -1.0;
      const std::size_t i = tree.nearest(q, &d2);
      const double want = brute_nearest(pts, present, q, KdTree2d::kNone);
      if (!std::isfinite(want)) {
        EXPECT_EQ(i, KdTree2d::kNone);
        continue;
      }
      ASSERT_NE(i, KdTree2d::kNone);
      EXPECT_TRUE(present[i]);
      EXPECT_DOUBLE_EQ(d2, want);
      EXPECT_DOUBLE_EQ((pts[i] - q).squaredNorm(), want);
      std::set<std::size_t> got, expected;
      tree.for_each_within(q, 7.5, [&](std::size_t j, double dd) {
        EXPECT_DOUBLE_EQ(dd, (pts[j] - q).squaredNorm());
        EXPECT_TRUE(got.insert(j).second) << "reported twice";
      });
      for (std::size_t j = 0; j < pts.size(); ++j)
        if (present[j] && (pts[j] - q).squaredNorm() <= 7.5 * 7.5) expected.insert(j);
      EXPECT_EQ(got, expected);
    }
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (!present[k]) continue;
      double d2 = 0.0;
      tree.nearest_except(pts[k], k, &d2);
      EXPECT_DOUBLE_EQ(d2, brute_nearest(pts, present, pts[k], k));
    }
    // Remove a third of the points; the tree must forget them.
    for (std::size_t k = 0; k < pts.size(); ++k)
      if (rng() % 3 == 0 && present[k]) {
        tree.remove(k);
        tree.remove(k);  // idempotent
        present[k] = 0;
      }
    EXPECT_EQ(tree.alive(), static_cast<std::size_t>(std::count(present.begin(), present.end(), 1)));
  }
}

TEST(KdTree, RandomPointsMatchBruteForce) { expect_matches_brute_force(random_points(500, 3, 50.0), 3); }

TEST(KdTree, ClusteredAndCoincidentPointsMatchBruteForce) {
  auto pts = random_points(200, 5, 0.01);              // a tight cluster
  for (int k = 0; k < 100; ++k) pts.emplace_back(10.0, -4.0);  // 100 coincident points
  for (const auto& p : random_points(50, 6, 50.0)) pts.push_back(p);
  expect_matches_brute_force(pts, 7);
}

TEST(KdTree, EmptyAndAllRemoved) {
  KdTree2d empty{std::vector<Eigen::Vector2d>{}};
  EXPECT_EQ(empty.nearest({0, 0}), KdTree2d::kNone);
  KdTree2d one(std::vector<Eigen::Vector2d>{{1, 2}});
  EXPECT_EQ(one.nearest({0, 0}), 0u);
  EXPECT_EQ(one.nearest_except({0, 0}, 0), KdTree2d::kNone);
  one.remove(0);
  EXPECT_EQ(one.nearest({0, 0}), KdTree2d::kNone);
  int calls = 0;
  one.for_each_within({1, 2}, 10.0, [&](std::size_t, double) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
