// SPDX-License-Identifier: MIT
#pragma once
// The one interface every CAN transport implements: SocketCAN, candump replay, loopback.
#include <chrono>
#include <cstdint>
#include <string_view>

#include "fsd/can/frame.hpp"
#include "fsd/core/status.hpp"

namespace fsd::can {

enum class ReceiveStatus {
  frame,    ///< *frame holds a received frame
  timeout,  ///< nothing arrived in time
  closed,   ///< no frame will ever arrive (end of a replayed log, bus gone)
  error,    ///< the transport failed; see last_error()
};

class Transport {
 public:
  virtual ~Transport() = default;
  virtual Status send(const Frame& frame) = 0;
  /// Waits at most `timeout` for a frame; `time_ns` (when given) receives its time stamp
  /// (the log's for replay, the kernel's or steady clock's otherwise).
  virtual ReceiveStatus receive(Frame* frame, std::chrono::microseconds timeout,
                                std::int64_t* time_ns = nullptr) = 0;
  /// Why the last call failed.
  virtual const Status& last_error() const noexcept = 0;
};

}  // namespace fsd::can
