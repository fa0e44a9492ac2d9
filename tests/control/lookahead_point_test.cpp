// SPDX-License-Identifier: MIT
// control::lookahead_point against a brute-force walk along a densely sampled polyline.
#include "fsd/control/lookahead_point.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace {

using fsd::control::lookahead_point;
using V = Eigen::Vector2d;

// Walks each segment in 1e-5 steps and returns the first sample at >= look from `from`
// on the first segment whose end is that far (the vertex itself when the segment starts
// outside the circle).
V brute_force(const std::vector<V>& path, const V& from, double look) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    if ((path[i] - from).norm() < look) continue;
    if ((path[i - 1] - from).norm() >= look) return path[i];
    for (int k = 0; k <= 100000; ++k) {
      const V q = path[i - 1] + (k / 100000.0) * (path[i] - path[i - 1]);
      if ((q - from).norm() >= look) return q;
    }
    return path[i];
  }
  return path.back();
}

TEST(LookaheadPoint, StraightPathGivesThePointAtTheLookahead) {
  const std::vector<V> path{{0, 0}, {5, 0}, {10, 0}};
  const V p = lookahead_point(path, V(0.5, 0.3), 3.0);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.x(), 0.5 + std::sqrt(9.0 - 0.09), 1e-12);  // |p - from| = 3
}

TEST(LookaheadPoint, SparseVertexIsNotTheTarget) {
  // The old rule aimed at (6, 0); the interpolated point is 2.5 m from the car.
  const std::vector<V> path{{0, 0}, {6, 0}};
  const V p = lookahead_point(path, V(0, 0), 2.5);
  EXPECT_NEAR(p.x(), 2.5, 1e-12);
}

TEST(LookaheadPoint, PathInsideTheCircleGivesItsEnd) {
  const std::vector<V> path{{0, 0}, {1, 0}, {1, 1}};
  EXPECT_EQ(lookahead_point(path, V(0, 0), 5.0), V(1, 1));
  const std::vector<V> one{{2, 3}};
  EXPECT_EQ(lookahead_point(one, V(0, 0), 1.0), V(2, 3));
}

TEST(LookaheadPoint, PathStartingOutsideTheCircleGivesTheNextVertex) {
  const std::vector<V> path{{10, 0}, {12, 0}, {14, 0}};
  EXPECT_EQ(lookahead_point(path, V(0, 0), 2.0), V(12, 0));
}

TEST(LookaheadPoint, MatchesBruteForceOnRandomHairpins) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    // A U-turn of radius 1.5-4 m sampled at 2-6 m chords, the car near its start.
    const double r = 2.75 + 1.25 * u(rng), chord = 4.0 + 2.0 * u(rng);
    std::vector<V> path{{0.3 * u(rng), 0.3 * u(rng)}};
    for (double s = chord; s < 3.0 * r + 8.0; s += chord) {
      const double phi = std::min(s / r, M_PI);
      path.emplace_back(r * std::sin(phi) - std::max(0.0, s - M_PI * r), r - r * std::cos(phi));
    }
    const V from(0.5 * u(rng), 0.5 * u(rng));
    const double look = 2.5 + 2.0 * (u(rng) + 1.0);
    const V got = lookahead_point(path, from, look);
    const V want = brute_force(path, from, look);
    EXPECT_LT((got - want).norm(), 1e-3) << "trial " << trial;
  }
}

}  // namespace
