// SPDX-License-Identifier: MIT
#pragma once
// When a simulated sensor fires: fixed rate with exact sample times
// t_k = first_sample_s + k / rate_hz (computed from k, so there is no drift),
// a constant latency, and scheduled outages.
//
// The runner calls the sensors every physics step (200-1000 Hz). A sample is
// due as soon as the physics time has reached t_k (within kTimeTolerance_s, so
// a step time n * dt that rounds to just below t_k still counts). The reading
// then uses the truth of that physics step but is stamped with the exact t_k:
// with the physics step dt the truth is at most dt old-or-new relative to the
// stamp, which is the usual zero-order-hold of a fixed-step simulator.
// If a physics step jumps over several sample times only the latest one is
// produced; the others are counted in skipped_samples().
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fsd/core/assert.hpp"
#include "fsd/sim/truth.hpp"

namespace fsd::sim {

/// Half-open time interval [start_s, end_s).
struct TimeInterval {
  double start_s = 0.0;
  double end_s = 0.0;
  constexpr bool contains(double t_s) const noexcept { return t_s >= start_s && t_s < end_s; }
};

/// True when `t_s` lies in any of the intervals.
inline bool in_any(const std::vector<TimeInterval>& intervals, double t_s) noexcept {
  for (const TimeInterval& i : intervals)
    if (i.contains(t_s)) return true;
  return false;
}

namespace detail {
inline bool fail_with(std::string* why, std::string_view prefix, std::string_view msg) {
  if (why) {
    why->assign(prefix);
    why->append(msg);
  }
  return false;
}
inline bool finite_nonneg(double v) noexcept { return std::isfinite(v) && v >= 0.0; }
inline bool finite_pos(double v) noexcept { return std::isfinite(v) && v > 0.0; }
inline bool probability(double p) noexcept { return p >= 0.0 && p <= 1.0; }  // false for NaN

/// Checks a list of intervals; names the offending one as `<prefix><name>[i]`.
inline bool valid_intervals(const std::vector<TimeInterval>& v, std::string_view prefix,
                            std::string_view name, std::string* why) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i].start_s) || !std::isfinite(v[i].end_s) || !(v[i].start_s < v[i].end_s)) {
      if (why) {
        why->assign(prefix);
        why->append(name);
        // Appended piece by piece: GCC 12's -Wrestrict misfires at -O3 on
        // "literal" + std::string&& (GCC bug 105651).
        why->append("[");
        why->append(std::to_string(i));
        why->append("] must be finite with start_s < end_s");
      }
      return false;
    }
  }
  return true;
}
}  // namespace detail

struct ScheduleOptions {
  double rate_hz = 100.0;        ///< sample rate, > 0
  double latency_s = 0.0;        ///< arrival_s = t_s + latency_s, >= 0
  double first_sample_s = 0.0;   ///< time of sample k = 0 (phase between sensors)
  std::vector<TimeInterval> outages;  ///< no reading for sample times inside these

  /// `prefix` is prepended to the field name in the message (e.g. "schedule.").
  bool valid(std::string* why = nullptr, std::string_view prefix = "") const {
    if (!detail::finite_pos(rate_hz)) return detail::fail_with(why, prefix, "rate_hz must be finite and > 0");
    if (!detail::finite_nonneg(latency_s))
      return detail::fail_with(why, prefix, "latency_s must be finite and >= 0");
    if (!std::isfinite(first_sample_s)) return detail::fail_with(why, prefix, "first_sample_s must be finite");
    return detail::valid_intervals(outages, prefix, "outages", why);
  }
};

/// Why the last poll() produced nothing although it was not simply "not due".
enum class PollError : unsigned char {
  none = 0,
  non_finite_input,     ///< truth time or state contains NaN/Inf: ignored
  time_went_backwards,  ///< truth time older than the previous poll: ignored
};

constexpr std::string_view to_string(PollError e) noexcept {
  switch (e) {
    case PollError::none: return "none";
    case PollError::non_finite_input: return "non_finite_input";
    case PollError::time_went_backwards: return "time_went_backwards";
  }
  return "unknown_poll_error";
}

/// The timing state machine shared by every sensor simulator.
class SensorSchedule {
 public:
  /// Accepted early arrival of the physics clock at a sample time.
  static constexpr double kTimeTolerance_s = 1e-9;

  SensorSchedule() = default;
  /// `options` must be valid (FSD_ASSERT): the sensors' create() checks them, naming the field.
  explicit SensorSchedule(ScheduleOptions options) : options_(std::move(options)) {
    FSD_ASSERT(options_.valid(), "invalid ScheduleOptions (build the sensor with create() to get the reason)");
  }

  const ScheduleOptions& options() const noexcept { return options_; }

  /// Exact time of sample k.
  double sample_time(std::int64_t k) const noexcept {
    return options_.first_sample_s + static_cast<double>(k) / options_.rate_hz;
  }
  /// Time of the next sample that has not been consumed yet.
  double next_sample_time() const noexcept { return sample_time(next_k_); }

  /// Consumes the latest sample time <= t_s (+ tolerance), if any has not been
  /// consumed yet. Sets *sample_t_s and *in_outage and returns true then.
  /// Time must not go backwards (the caller checks; see check_time()).
  bool due(double t_s, double* sample_t_s, bool* in_outage) noexcept {
    const double t = t_s + kTimeTolerance_s;
    if (t < sample_time(next_k_)) return false;
    // Jump close to the latest due sample with one division, then fix rounding.
    std::int64_t k = next_k_;
    const double guess = std::floor((t - options_.first_sample_s) * options_.rate_hz);
    if (guess > static_cast<double>(k) && guess < 9.0e15) k = static_cast<std::int64_t>(guess);
    while (k > next_k_ && sample_time(k) > t) --k;
    while (sample_time(k + 1) <= t) ++k;
    skipped_ += static_cast<std::uint64_t>(k - next_k_);
    next_k_ = k + 1;
    *sample_t_s = sample_time(k);
    *in_outage = in_any(options_.outages, *sample_t_s);
    if (*in_outage) ++outage_samples_;
    return true;
  }

  /// The gate every sensor's poll() starts with: rejects non-finite truth and
  /// time going backwards (state unchanged, last_error() says why), then
  /// consumes a due sample. True when a reading must be produced now, stamped
  /// *sample_t_s (false when nothing is due or the sample is in an outage).
  bool gate(const TruthSample& truth, double* sample_t_s) noexcept {
    if (!is_finite(truth)) {
      last_error_ = PollError::non_finite_input;
      return false;
    }
    if (truth.t_s < last_t_s_) {
      last_error_ = PollError::time_went_backwards;
      return false;
    }
    last_error_ = PollError::none;
    last_t_s_ = truth.t_s;
    bool outage = false;
    return due(truth.t_s, sample_t_s, &outage) && !outage;
  }

  /// Why the last gate() call was rejected; none when it was accepted.
  PollError last_error() const noexcept { return last_error_; }
  double last_time_s() const noexcept { return last_t_s_; }

  static bool is_finite(const TruthSample& s) noexcept {
    return std::isfinite(s.t_s) && std::isfinite(s.pose.x) && std::isfinite(s.pose.y) &&
           std::isfinite(s.pose.yaw) && s.velocity_mps.allFinite() && std::isfinite(s.yaw_rate_radps) &&
           s.accel_mps2.allFinite() && std::isfinite(s.steer_rad);
  }

  /// Sample times jumped over because a physics step spanned several of them.
  std::uint64_t skipped_samples() const noexcept { return skipped_; }
  /// Sample times that fell into an outage (no reading produced).
  std::uint64_t outage_samples() const noexcept { return outage_samples_; }

 private:
  ScheduleOptions options_{};
  std::int64_t next_k_ = 0;
  std::uint64_t skipped_ = 0;
  std::uint64_t outage_samples_ = 0;
  PollError last_error_ = PollError::none;
  double last_t_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace fsd::sim
