// SPDX-License-Identifier: MIT
#pragma once
// Deterministic random numbers for the simulator.
//
// std::mt19937_64's output sequence is fixed by the C++ standard, but the
// std::*_distribution classes are not: libstdc++, libc++ and MSVC turn the same
// engine output into different normal samples. SimRandom therefore does its own
// sampling on top of the raw engine, so a seed gives the same noise on every
// standard library (up to libm's last-bit rounding of log/sqrt/cos).
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace fsd::sim {

/// SplitMix64 finaliser: a well-mixed 64-bit hash. Used to derive independent
/// sub-seeds, so GnssSim(seed) and ImuSim(seed) do not draw the same noise.
constexpr std::uint64_t mix_seed(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Seed of sub-stream `stream` of `seed` (stream ids are arbitrary constants).
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) noexcept {
  return mix_seed(mix_seed(seed) ^ mix_seed(stream + 0x5851F42D4C957F2Dull));
}

/// Seeded RNG: uniform, normal (Box-Muller), Bernoulli, Poisson. Copyable
/// (a copy continues the same sequence); no allocation after construction.
class SimRandom {
 public:
  explicit SimRandom(std::uint64_t seed = 0) noexcept : engine_(seed) {}

  /// Raw 64 bits from the engine.
  std::uint64_t bits() noexcept { return engine_(); }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) for small n (bias < n / 2^53); n = 0 gives 0.
  std::uint64_t uniform_index(std::uint64_t n) noexcept {
    if (n == 0) return 0;
    const auto i = static_cast<std::uint64_t>(uniform() * static_cast<double>(n));
    return i < n ? i : n - 1;
  }

  /// Standard normal N(0, 1), Box-Muller; the second value of each pair is cached.
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // 1 - uniform() is in (0, 1], so the log is finite.
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  /// N(mean, sigma^2).
  double normal(double mean, double sigma) noexcept { return mean + sigma * normal(); }

  /// True with probability p (p <= 0 never, p >= 1 always).
  bool bernoulli(double p) noexcept { return uniform() < p; }

  /// Poisson(lambda) by Knuth's product method (exact; fine for the small
  /// per-frame means used here), clamped to `max_count`.
  unsigned poisson(double lambda, unsigned max_count) noexcept {
    if (!(lambda > 0.0)) return 0;
    const double limit = std::exp(-lambda);
    unsigned k = 0;
    double p = uniform();
    while (p > limit && k < max_count) {
      ++k;
      p *= uniform();
    }
    return k;
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace fsd::sim
