// SPDX-License-Identifier: MIT
#pragma once
// SocketCAN (Linux raw CAN socket) transport, and the framing between fsd::can::Frame and
// the kernel's struct can_frame (16 bytes) / struct canfd_frame (72 bytes). The framing is
// plain byte work so it is tested on machines without CAN support in the kernel.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "fsd/can/transport.hpp"

namespace fsd::can {

inline constexpr std::size_t kSocketCanFrameSize = 16;    // sizeof(struct can_frame)
inline constexpr std::size_t kSocketCanFdFrameSize = 72;  // sizeof(struct canfd_frame)

/// Writes the kernel representation of `f` (can_frame for classic, canfd_frame for FD)
/// into `out`; returns the bytes used (16 or 72), or 0 for an invalid frame.
std::size_t to_socketcan(const Frame& f, std::span<std::uint8_t, kSocketCanFdFrameSize> out) noexcept;

/// Reads a can_frame (16 bytes) or canfd_frame (72 bytes) as returned by read(2).
/// Fails for other sizes, error frames and inconsistent lengths.
Expected<Frame> from_socketcan(std::span<const std::uint8_t> bytes);

struct SocketCanOptions {
  bool fd_frames = true;        ///< enable CAN_RAW_FD_FRAMES (send and receive FD frames)
  bool receive_own = false;     ///< CAN_RAW_RECV_OWN_MSGS
};

class SocketCanTransport final : public Transport {
 public:
  /// Opens and binds a raw CAN socket on `interface` (e.g. "can0", "vcan0"); unavailable
  /// when the kernel has no CAN support or the interface does not exist.
  static Expected<std::unique_ptr<SocketCanTransport>> open(std::string_view interface,
                                                            const SocketCanOptions& options = {});
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  Status send(const Frame& frame) override;
  ReceiveStatus receive(Frame* frame, std::chrono::microseconds timeout,
                        std::int64_t* time_ns = nullptr) override;
  const Status& last_error() const noexcept override { return error_; }

 private:
  SocketCanTransport(int fd, bool fd_frames) : fd_(fd), fd_frames_(fd_frames) {}
  int fd_ = -1;
  bool fd_frames_ = false;
  Status error_;
};

}  // namespace fsd::can
