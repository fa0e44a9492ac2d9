// SPDX-License-Identifier: MIT
#pragma once
// Per-module run-time figures of the stack (EKF, SLAM, planning, control): how long
// each call took (median, p99, max) and how often the module failed. A fixed
// log-spaced histogram, so recording never allocates and the memory is bounded
// however long the car drives: bin k holds durations in [t0 * 2^(k/16), t0 * 2^((k+1)/16)),
// t0 = 100 ns, i.e. a percentile is known to within 4.4 % (one bin), up to ~7 min.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

namespace fsd::mission {

class ModuleTiming {
 public:
  static constexpr int kBinsPerOctave = 16;
  static constexpr std::size_t kBins = 32 * kBinsPerOctave;  // 100 ns ... 100 ns * 2^32
  static constexpr double kFirstBinS = 1e-7;

  /// One call of the module that took `seconds` (negative or non-finite: not counted).
  void record(double seconds, bool failed = false) noexcept {
    if (failed) ++failures_;
    if (!(seconds >= 0.0) || !std::isfinite(seconds)) return;
    ++bins_[bin_of(seconds)];
    ++count_;
    total_s_ += seconds;
    if (seconds > max_s_) max_s_ = seconds;
  }
  /// A failure with no timed call (e.g. the module could not run).
  void record_failure() noexcept { ++failures_; }

  std::uint64_t count() const noexcept { return count_; }
  std::uint64_t failures() const noexcept { return failures_; }
  double max_s() const noexcept { return max_s_; }
  double mean_s() const noexcept { return count_ ? total_s_ / static_cast<double>(count_) : 0.0; }
  /// The q-quantile (0 <= q <= 1) as the geometric centre of its bin; 0 with no calls.
  double quantile_s(double q) const noexcept {
    if (count_ == 0) return 0.0;
    q = std::clamp(q, 0.0, 1.0);
    // The smallest bin whose cumulative count reaches ceil(q * n) (at least 1).
    const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
    std::uint64_t seen = 0;
    for (std::size_t k = 0; k < kBins; ++k) {
      seen += bins_[k];
      if (seen >= rank) return std::min(max_s_, bin_centre_s(k));
    }
    return max_s_;
  }
  double median_s() const noexcept { return quantile_s(0.5); }
  double p99_s() const noexcept { return quantile_s(0.99); }

  static std::size_t bin_of(double seconds) noexcept {
    if (seconds <= kFirstBinS) return 0;
    const double k = std::floor(kBinsPerOctave * std::log2(seconds / kFirstBinS));
    return k >= static_cast<double>(kBins - 1) ? kBins - 1 : static_cast<std::size_t>(k);
  }
  static double bin_centre_s(std::size_t k) noexcept {
    return kFirstBinS * std::exp2((static_cast<double>(k) + 0.5) / kBinsPerOctave);
  }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0, failures_ = 0;
  double total_s_ = 0.0, max_s_ = 0.0;
};

/// The stack's modules. What one "call" and one "failure" are:
///   ekf:      the samples of one step fused and the estimate extrapolated; failure: no
///             valid estimate after the car may move, or a non-finite state
///   slam:     one cone frame (propagation to its capture time, GNSS weights, update);
///             failure: the weights degenerated (reset) or a kidnap alarm
///   planning: one gate-tree search (local path on lap 1, the full map at its end);
///             failure: no path / no closed loop
///   control:  one control command (pure pursuit on lap 1, an MPC solve when racing);
///             failure: the MPC's solution was not usable
struct StackTimings {
  ModuleTiming ekf, slam, planning, control;
};

constexpr std::string_view kStackModuleNames[4] = {"ekf", "slam", "planning", "control"};

}  // namespace fsd::mission
