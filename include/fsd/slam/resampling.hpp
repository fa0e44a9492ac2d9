// SPDX-License-Identifier: MIT
#pragma once
// Particle weights in log space: normalisation (with the degenerate-set reset),
// the effective sample size n_eff = 1 / sum(w_i^2), and low-variance
// (systematic) resampling (Thrun, Burgard, Fox, "Probabilistic Robotics", table 4.4).
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

namespace fsd::slam {

/// Outcome of normalising a set of log weights.
struct NormalizedWeights {
  double n_eff = 0.0;  ///< effective sample size in [1, N]
  bool reset = false;  ///< the set was degenerate (all zero, NaN or empty mass): weights made uniform
};

/// Turns log weights into normalised linear weights `w` (sum 1). A set whose
/// weights are all zero, -inf, +inf or NaN (or any NaN) is reset to uniform
/// and flagged: the filter must never propagate NaN.
inline NormalizedWeights normalize_log_weights(std::span<const double> log_w, std::span<double> w) noexcept {
  NormalizedWeights out;
  const std::size_t n = log_w.size();
  if (n == 0) return out;
  double max_lw = -std::numeric_limits<double>::infinity();
  bool bad = false;
  for (double lw : log_w) {
    if (std::isnan(lw) || lw == std::numeric_limits<double>::infinity()) bad = true;
    if (lw > max_lw) max_lw = lw;
  }
  double sum = 0.0;
  if (!bad && std::isfinite(max_lw)) {
    for (std::size_t i = 0; i < n; ++i) {
      w[i] = std::exp(log_w[i] - max_lw);
      sum += w[i];
    }
  }
  if (bad || !(sum > 0.0) || !std::isfinite(sum)) {
    for (std::size_t i = 0; i < n; ++i) w[i] = 1.0 / static_cast<double>(n);
    out.reset = true;
    out.n_eff = static_cast<double>(n);
    return out;
  }
  double sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w[i] /= sum;
    sq += w[i] * w[i];
  }
  out.n_eff = 1.0 / sq;
  return out;
}

/// n_eff of normalised weights.
inline double effective_sample_size(std::span<const double> w) noexcept {
  double sq = 0.0;
  for (double x : w) sq += x * x;
  return sq > 0.0 ? 1.0 / sq : 0.0;
}

/// Low-variance resampling: one uniform draw `u0` in [0, 1/N), then the
/// particles at the comb u0 + k/N of the cumulative weights. Writes N source
/// indices (ascending) to `parents`. O(N), no allocation.
inline void low_variance_resample(std::span<const double> w, double u0_unit, std::span<std::size_t> parents) noexcept {
  const std::size_t n = w.size();
  if (n == 0) return;
  const double step = 1.0 / static_cast<double>(parents.size());
  double u = u0_unit * step;
  double c = w[0];
  std::size_t i = 0;
  for (std::size_t k = 0; k < parents.size(); ++k) {
    while (u > c && i + 1 < n) c += w[++i];
    parents[k] = i;
    u += step;
  }
}

}  // namespace fsd::slam
