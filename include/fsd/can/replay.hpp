// SPDX-License-Identifier: MIT
#pragma once
// Replaying a candump log: with the original timing (optionally sped up) or as fast as
// possible. Record k is due at start + (t_k - t_0) / speed; records without a time stamp,
// or older than the previous one, are due at once (a log is never replayed backwards).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <memory>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "fsd/can/candump.hpp"
#include "fsd/can/transport.hpp"

namespace fsd::can {

struct ReplayOptions {
  bool original_timing = true;  ///< false: as fast as possible
  double speed = 1.0;           ///< time-lapse factor for original timing (2 = twice as fast)

  bool valid(std::string* why) const {
    if (!(speed > 0.0) || !std::isfinite(speed)) {
      if (why) *why = "speed must be a positive finite number";
      return false;
    }
    return true;
  }
};

/// A clock for pacing: now() and sleep_until(). Tests pass a fake one.
template <typename C>
concept ReplayClock = requires(C& c, typename C::time_point t) {
  { c.now() } -> std::convertible_to<typename C::time_point>;
  c.sleep_until(t);
};

struct SteadyReplayClock {
  using time_point = std::chrono::steady_clock::time_point;
  time_point now() const { return std::chrono::steady_clock::now(); }
  void sleep_until(time_point t) const { std::this_thread::sleep_until(t); }
};

/// When, relative to the first record, each record is due (nanoseconds of wall time).
class ReplaySchedule {
 public:
  /// Invalid options are an error naming the field.
  static Expected<ReplaySchedule> create(const ReplayOptions& o) {
    std::string why;
    if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "ReplayOptions: " + why);
    return ReplaySchedule(o);
  }
  std::int64_t due_ns(const LogRecord& r) noexcept {
    if (!options_.original_timing) return 0;
    if (!r.has_timestamp) return last_due_;
    if (!started_) {
      started_ = true;
      t0_ = r.time_ns;
    }
    const auto due = static_cast<std::int64_t>(static_cast<double>(r.time_ns - t0_) / options_.speed);
    last_due_ = std::max(last_due_, due);
    return last_due_;
  }

 private:
  explicit ReplaySchedule(const ReplayOptions& o) : options_(o) {}

  ReplayOptions options_;
  bool started_ = false;
  std::int64_t t0_ = 0;
  std::int64_t last_due_ = 0;
};

/// Hands every record to `sink(const LogRecord&)` at its time; stops at the first sink
/// result that is not ok and returns it.
template <typename Sink, ReplayClock Clock = SteadyReplayClock>
Status replay(std::span<const LogRecord> records, Sink&& sink, const ReplayOptions& options,
              Clock clock = Clock{}) {
  auto schedule = ReplaySchedule::create(options);
  if (!schedule) return schedule.error();
  const auto start = clock.now();
  for (const LogRecord& r : records) {
    const std::int64_t due = schedule->due_ns(r);
    if (options.original_timing) clock.sleep_until(start + std::chrono::nanoseconds(due));
    Status s = sink(r);
    if (!s.ok()) return s;
  }
  return Status::ok_status();
}

/// A Transport that receives the frames of a candump log at their times and records what
/// is sent (the commands a stack produced on a replayed drive).
class CandumpReplayTransport final : public Transport {
 public:
  using Clock = std::chrono::steady_clock;
  /// Invalid options are an error naming the field.
  static Expected<std::unique_ptr<CandumpReplayTransport>> create(std::vector<LogRecord> records,
                                                                  const ReplayOptions& options) {
    auto schedule = ReplaySchedule::create(options);
    if (!schedule) return schedule.error();
    return std::unique_ptr<CandumpReplayTransport>(
        new CandumpReplayTransport(std::move(records), options, std::move(*schedule)));
  }

  Status send(const Frame& frame) override;
  ReceiveStatus receive(Frame* frame, std::chrono::microseconds timeout,
                        std::int64_t* time_ns = nullptr) override;
  const Status& last_error() const noexcept override { return error_; }

  const std::vector<Frame>& sent() const noexcept { return sent_; }
  std::size_t remaining() const noexcept { return records_.size() - next_; }

 private:
  CandumpReplayTransport(std::vector<LogRecord> records, const ReplayOptions& options, ReplaySchedule schedule)
      : records_(std::move(records)), options_(options), schedule_(std::move(schedule)) {}

  std::vector<LogRecord> records_;
  ReplayOptions options_;
  ReplaySchedule schedule_;
  std::size_t next_ = 0;
  bool started_ = false;
  Clock::time_point start_{};
  bool due_known_ = false;
  Clock::time_point due_{};
  std::vector<Frame> sent_;
  Status error_;
};

}  // namespace fsd::can
