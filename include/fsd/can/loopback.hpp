// SPDX-License-Identifier: MIT
#pragma once
// An in-process CAN bus for tests and simulations: every frame sent on one endpoint is
// received by every other endpoint (and by the sender too with `echo`). Thread-safe.
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "fsd/can/transport.hpp"

namespace fsd::can {

class LoopbackBus;

class LoopbackEndpoint final : public Transport {
 public:
  ~LoopbackEndpoint() override;
  Status send(const Frame& frame) override;
  ReceiveStatus receive(Frame* frame, std::chrono::microseconds timeout,
                        std::int64_t* time_ns = nullptr) override;
  const Status& last_error() const noexcept override { return error_; }

 private:
  friend class LoopbackBus;
  LoopbackEndpoint(std::shared_ptr<LoopbackBus> bus, bool echo) : bus_(std::move(bus)), echo_(echo) {}
  struct Item {
    Frame frame;
    std::int64_t time_ns;
  };
  std::shared_ptr<LoopbackBus> bus_;
  bool echo_;
  std::deque<Item> queue_;  // guarded by bus_->mutex_
  std::condition_variable cv_;
  Status error_;
};

class LoopbackBus : public std::enable_shared_from_this<LoopbackBus> {
 public:
  static std::shared_ptr<LoopbackBus> create() { return std::shared_ptr<LoopbackBus>(new LoopbackBus()); }
  /// A new endpoint on this bus; it keeps the bus alive.
  std::unique_ptr<LoopbackEndpoint> open(bool echo = false);
  /// Frames queued for an endpoint beyond this are dropped (a bus has no infinite buffer).
  static constexpr std::size_t kQueueLimit = 1 << 16;

 private:
  friend class LoopbackEndpoint;
  LoopbackBus() = default;
  std::mutex mutex_;
  std::vector<LoopbackEndpoint*> endpoints_;
};

}  // namespace fsd::can
