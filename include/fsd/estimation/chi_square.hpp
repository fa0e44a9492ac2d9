// SPDX-License-Identifier: MIT
#pragma once
// Chi-square distribution helpers for innovation gating and consistency bounds.
// Computed once at set-up (never in the filter's hot path), so plain iterative
// numerics are fine: the regularised lower incomplete gamma function by its
// series / continued fraction (Numerical Recipes, "gammp"), inverted by bisection.
#include <cmath>
#include <limits>

namespace fsd::estimation {

/// Regularised lower incomplete gamma function P(a, x), a > 0, x >= 0.
/// Returns NaN for invalid arguments.
inline double regularized_gamma_p(double a, double x) noexcept {
  if (!(a > 0.0) || !(x >= 0.0) || !std::isfinite(a)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return 0.0;
  if (!std::isfinite(x)) return 1.0;
  const double log_prefactor = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // Series: P = e^{-x} x^a / Gamma(a+1) * sum x^n / ((a+1)...(a+n)).
    double term = 1.0 / a, sum = term, ap = a;
    for (int n = 0; n < 1000; ++n) {
      ap += 1.0;
      term *= x / ap;
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return sum * std::exp(log_prefactor);
  }
  // Continued fraction for Q = 1 - P (modified Lentz).
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefactor) * h;
}

/// Cumulative distribution function of chi-square with `dof` degrees of freedom.
inline double chi_square_cdf(double x, double dof) noexcept {
  if (!(dof > 0.0) || std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  if (x <= 0.0) return 0.0;
  return regularized_gamma_p(0.5 * dof, 0.5 * x);
}

/// Quantile (inverse CDF) of chi-square: the x with P(chi2_dof <= x) = p.
/// Valid for dof > 0 and p in (0, 1); returns NaN otherwise.
inline double chi_square_quantile(double p, double dof) noexcept {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0) || !std::isfinite(dof))
    return std::numeric_limits<double>::quiet_NaN();
  double lo = 0.0, hi = dof + 10.0 * std::sqrt(2.0 * dof) + 50.0;
  while (chi_square_cdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace fsd::estimation
