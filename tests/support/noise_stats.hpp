// SPDX-License-Identifier: MIT
#pragma once
// Running mean / standard deviation (Welford) and the noise check the sensor
// tests share: mean within 5 standard errors, standard deviation within 5 %.
#include <gtest/gtest.h>

#include <cmath>

namespace fsd::testing {

struct Moments {
  double n = 0, mean = 0, m2 = 0;
  void add(double x) {
    n += 1;
    const double d = x - mean;
    mean += d / n;
    m2 += d * (x - mean);
  }
  double sd() const { return std::sqrt(m2 / (n - 1)); }
};

inline void expect_noise(const Moments& m, double mean, double sigma, const char* what) {
  EXPECT_NEAR(m.mean, mean, 5.0 * sigma / std::sqrt(m.n)) << what;
  EXPECT_NEAR(m.sd(), sigma, 0.05 * sigma) << what;
}

}  // namespace fsd::testing
