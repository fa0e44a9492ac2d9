// SPDX-License-Identifier: MIT
#include "fsd/slam/resampling.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "fsd/slam/slam_random.hpp"

namespace {
using namespace fsd::slam;
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Resampling, UniformWeightsHaveFullEffectiveSize) {
  std::vector<double> lw(100, -3.7), w(100);
  const auto r = normalize_log_weights(lw, w);
  EXPECT_FALSE(r.reset);
  EXPECT_NEAR(r.n_eff, 100.0, 1e-9);
  for (double x : w) EXPECT_NEAR(x, 0.01, 1e-12);
}

TEST(Resampling, DegenerateSetHasEffectiveSizeOne) {
  std::vector<double> lw(50, -kInf), w(50);
  lw[17] = -1000.0;  // the only particle with mass, far below exp's range
  const auto r = normalize_log_weights(lw, w);
  EXPECT_FALSE(r.reset);
  EXPECT_NEAR(r.n_eff, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(w[17], 1.0);
}

TEST(Resampling, AllZeroOrNaNWeightsResetWithAFlag) {
  for (double bad : {-kInf, std::nan(""), kInf}) {
    std::vector<double> lw(10, -kInf), w(10, 123.0);
    lw[3] = bad;
    const auto r = normalize_log_weights(lw, w);
    EXPECT_TRUE(r.reset) << bad;
    EXPECT_NEAR(r.n_eff, 10.0, 1e-12);
    for (double x : w) {
      EXPECT_TRUE(std::isfinite(x));
      EXPECT_DOUBLE_EQ(x, 0.1);
    }
  }
}

TEST(Resampling, LowVarianceCopiesProportionally) {
  const std::vector<double> w{0.5, 0.25, 0.125, 0.125, 0.0};
  std::array<std::size_t, 8> parents{};
  for (double u : {0.01, 0.3, 0.99}) {
    low_variance_resample(w, u, parents);
    std::array<int, 5> count{};
    for (auto p : parents) ++count[p];
    // Systematic resampling: every count is floor or ceil of N w_i.
    EXPECT_EQ(count[0], 4);
    EXPECT_EQ(count[1], 2);
    EXPECT_EQ(count[2], 1);
    EXPECT_EQ(count[3], 1);
    EXPECT_EQ(count[4], 0);
    for (std::size_t k = 1; k < parents.size(); ++k) EXPECT_LE(parents[k - 1], parents[k]);
  }
}

TEST(Resampling, RandomSourceIsDeterministicAndNormal) {
  SlamRandom a(7), b(7);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.01);
}

}  // namespace
