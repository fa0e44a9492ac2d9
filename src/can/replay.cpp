// SPDX-License-Identifier: MIT
#include "fsd/can/replay.hpp"

#include <thread>

namespace fsd::can {

Status CandumpReplayTransport::send(const Frame& frame) {
  if (!is_valid(frame)) {
    error_ = Status(StatusCode::invalid_argument, "invalid frame (id, length or flags)");
    return error_;
  }
  sent_.push_back(frame);
  return Status::ok_status();
}

ReceiveStatus CandumpReplayTransport::receive(Frame* frame, std::chrono::microseconds timeout,
                                              std::int64_t* time_ns) {
  if (next_ >= records_.size()) return ReceiveStatus::closed;
  const auto now = Clock::now();
  if (!started_) {
    started_ = true;
    start_ = now;
  }
  const LogRecord& r = records_[next_];
  // The schedule is advanced once per record; remember the due time while waiting.
  if (!due_known_) {
    due_ = start_ + std::chrono::nanoseconds(schedule_.due_ns(r));
    due_known_ = true;
  }
  if (options_.original_timing && due_ > now) {
    if (due_ > now + timeout) {
      std::this_thread::sleep_for(timeout);
      return ReceiveStatus::timeout;
    }
    std::this_thread::sleep_until(due_);
  }
  *frame = r.frame;
  if (time_ns) *time_ns = r.time_ns;
  ++next_;
  due_known_ = false;
  return ReceiveStatus::frame;
}

}  // namespace fsd::can
