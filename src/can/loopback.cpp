// SPDX-License-Identifier: MIT
#include "fsd/can/loopback.hpp"

#include <algorithm>

namespace fsd::can {

std::unique_ptr<LoopbackEndpoint> LoopbackBus::open(bool echo) {
  std::unique_ptr<LoopbackEndpoint> e(new LoopbackEndpoint(shared_from_this(), echo));
  const std::lock_guard<std::mutex> lock(mutex_);
  endpoints_.push_back(e.get());
  return e;
}

LoopbackEndpoint::~LoopbackEndpoint() {
  const std::lock_guard<std::mutex> lock(bus_->mutex_);
  auto& v = bus_->endpoints_;
  v.erase(std::remove(v.begin(), v.end(), this), v.end());
}

Status LoopbackEndpoint::send(const Frame& frame) {
  if (!is_valid(frame)) {
    error_ = Status(StatusCode::invalid_argument, "invalid frame (id, length or flags)");
    return error_;
  }
  const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::steady_clock::now().time_since_epoch()).count();
  const std::lock_guard<std::mutex> lock(bus_->mutex_);
  for (LoopbackEndpoint* e : bus_->endpoints_) {
    if (e == this && !echo_) continue;
    if (e->queue_.size() >= LoopbackBus::kQueueLimit) continue;
    e->queue_.push_back({frame, now});
    e->cv_.notify_one();
  }
  return Status::ok_status();
}

ReceiveStatus LoopbackEndpoint::receive(Frame* frame, std::chrono::microseconds timeout, std::int64_t* time_ns) {
  std::unique_lock<std::mutex> lock(bus_->mutex_);
  if (!cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return ReceiveStatus::timeout;
  *frame = queue_.front().frame;
  if (time_ns) *time_ns = queue_.front().time_ns;
  queue_.pop_front();
  return ReceiveStatus::frame;
}

}  // namespace fsd::can
