// SPDX-License-Identifier: MIT
#include "fsd/estimation/chi_square.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fe = fsd::estimation;

// 2 dof: the chi-square is exponential, quantile = -2 ln(1 - p) in closed form.
TEST(EstimationChiSquare, TwoDofMatchesClosedForm) {
  for (double p : {0.01, 0.5, 0.9, 0.95, 0.99, 0.999, 0.99999}) {
    EXPECT_NEAR(fe::chi_square_quantile(p, 2), -2.0 * std::log(1.0 - p), 1e-8) << p;
    EXPECT_NEAR(fe::chi_square_cdf(-2.0 * std::log(1.0 - p), 2), p, 1e-12) << p;
  }
}

// 1 dof: P(chi2 <= x) = erf(sqrt(x / 2)).
TEST(EstimationChiSquare, OneDofMatchesErf) {
  for (double x : {0.01, 0.5, 1.0, 3.84, 10.0, 20.0})
    EXPECT_NEAR(fe::chi_square_cdf(x, 1), std::erf(std::sqrt(x / 2.0)), 1e-12) << x;
  EXPECT_NEAR(fe::chi_square_quantile(0.999, 1), 10.827566, 1e-5);
}

TEST(EstimationChiSquare, TableValues) {
  EXPECT_NEAR(fe::chi_square_quantile(0.95, 8), 15.507313, 1e-5);
  EXPECT_NEAR(fe::chi_square_quantile(0.025, 8), 2.179731, 1e-5);
  EXPECT_NEAR(fe::chi_square_quantile(0.975, 80), 106.628568, 1e-4);
  EXPECT_NEAR(fe::chi_square_quantile(0.999, 3), 16.266236, 1e-5);
}

TEST(EstimationChiSquare, BadArgumentsGiveNaN) {
  EXPECT_TRUE(std::isnan(fe::chi_square_quantile(0.0, 2)));
  EXPECT_TRUE(std::isnan(fe::chi_square_quantile(1.0, 2)));
  EXPECT_TRUE(std::isnan(fe::chi_square_quantile(0.5, 0)));
  EXPECT_TRUE(std::isnan(fe::chi_square_quantile(NAN, 2)));
  EXPECT_TRUE(std::isnan(fe::chi_square_cdf(NAN, 2)));
  EXPECT_TRUE(std::isnan(fe::regularized_gamma_p(-1.0, 1.0)));
  EXPECT_EQ(fe::chi_square_cdf(-1.0, 2), 0.0);
}
