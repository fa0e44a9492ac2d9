// SPDX-License-Identifier: MIT
#include "fsd/can/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>

namespace fsd::can {

// The framing below writes the kernel structs field by field; these pin their layout.
static_assert(sizeof(can_frame) == kSocketCanFrameSize);
static_assert(sizeof(canfd_frame) == kSocketCanFdFrameSize);
static_assert(offsetof(can_frame, data) == 8 && offsetof(canfd_frame, data) == 8);

std::size_t to_socketcan(const Frame& f, std::span<std::uint8_t, kSocketCanFdFrameSize> out) noexcept {
  if (!is_valid(f)) return 0;
  std::uint32_t id = f.id;
  if (f.extended) id |= CAN_EFF_FLAG;
  if (f.rtr) id |= CAN_RTR_FLAG;
  std::memset(out.data(), 0, out.size());
  if (f.fd) {
    canfd_frame k{};
    k.can_id = id;
    k.len = f.length;
    k.flags = static_cast<std::uint8_t>(CANFD_FDF | (f.brs ? CANFD_BRS : 0) | (f.esi ? CANFD_ESI : 0));
    std::memcpy(k.data, f.data.data(), f.length);
    std::memcpy(out.data(), &k, sizeof k);
    return sizeof k;
  }
  can_frame k{};
  k.can_id = id;
  k.len = f.length;
#ifdef CAN_MAX_RAW_DLC
  if (f.raw_dlc >= 9) k.len8_dlc = f.raw_dlc;
#endif
  if (!f.rtr) std::memcpy(k.data, f.data.data(), f.length);
  std::memcpy(out.data(), &k, sizeof k);
  return sizeof k;
}

Expected<Frame> from_socketcan(std::span<const std::uint8_t> bytes) {
  Frame f;
  std::uint32_t id = 0;
  if (bytes.size() == sizeof(can_frame)) {
    can_frame k;
    std::memcpy(&k, bytes.data(), sizeof k);
    if (k.len > CAN_MAX_DLEN) return Status(StatusCode::parse_error, "can_frame length above 8");
    id = k.can_id;
    f.length = k.len;
    f.rtr = (id & CAN_RTR_FLAG) != 0;
#ifdef CAN_MAX_RAW_DLC
    if (k.len == 8 && k.len8_dlc > 8 && k.len8_dlc <= CAN_MAX_RAW_DLC) f.raw_dlc = k.len8_dlc;
#endif
    if (!f.rtr) std::memcpy(f.data.data(), k.data, f.length);
  } else if (bytes.size() == sizeof(canfd_frame)) {
    canfd_frame k;
    std::memcpy(&k, bytes.data(), sizeof k);
    if (k.len > CANFD_MAX_DLEN || !is_valid_fd_length(k.len))
      return Status(StatusCode::parse_error, "canfd_frame length is not a CAN FD length");
    id = k.can_id;
    f.fd = true;
    f.length = k.len;
    f.brs = (k.flags & CANFD_BRS) != 0;
    f.esi = (k.flags & CANFD_ESI) != 0;
    std::memcpy(f.data.data(), k.data, f.length);
  } else {
    return Status(StatusCode::parse_error, "a SocketCAN frame has 16 or 72 bytes, got " + std::to_string(bytes.size()));
  }
  if (id & CAN_ERR_FLAG) return Status(StatusCode::unavailable, "error frame");
  f.extended = (id & CAN_EFF_FLAG) != 0;
  f.id = id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  return f;
}

Expected<std::unique_ptr<SocketCanTransport>> SocketCanTransport::open(std::string_view interface,
                                                                       const SocketCanOptions& options) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    return Status(StatusCode::invalid_argument, "interface name must have 1..15 characters");
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0)
    return Status(StatusCode::unavailable, std::string("cannot open a CAN socket (no SocketCAN in this kernel?): ") +
                                               std::strerror(errno));
  auto fail = [fd](const std::string& what) {
    const int e = errno;
    ::close(fd);
    return Status(StatusCode::unavailable, what + ": " + std::strerror(e));
  };
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, interface.data(), interface.size());
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) return fail("no CAN interface '" + std::string(interface) + "'");
  const int on = 1;
  if (options.fd_frames && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0)
    return fail("CAN FD frames not supported on " + std::string(interface));
  if (options.receive_own && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on) < 0)
    return fail("CAN_RAW_RECV_OWN_MSGS");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0)
    return fail("cannot bind to " + std::string(interface));
  return std::unique_ptr<SocketCanTransport>(new SocketCanTransport(fd, options.fd_frames));
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) ::close(fd_);
}

Status SocketCanTransport::send(const Frame& frame) {
  std::array<std::uint8_t, kSocketCanFdFrameSize> buf;
  const std::size_t n = to_socketcan(frame, buf);
  if (n == 0) return error_ = Status(StatusCode::invalid_argument, "invalid frame (id, length or flags)");
  if (frame.fd && !fd_frames_) return error_ = Status(StatusCode::invalid_argument, "CAN FD frames are disabled");
  const ssize_t w = ::write(fd_, buf.data(), n);
  if (w != static_cast<ssize_t>(n))
    return error_ = Status(StatusCode::unavailable, std::string("write: ") + std::strerror(errno));
  return Status::ok_status();
}

ReceiveStatus SocketCanTransport::receive(Frame* frame, std::chrono::microseconds timeout, std::int64_t* time_ns) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = static_cast<int>((timeout.count() + 999) / 1000);
  const int r = ::poll(&p, 1, ms);
  if (r == 0) return ReceiveStatus::timeout;
  if (r < 0) {
    error_ = Status(StatusCode::unavailable, std::string("poll: ") + std::strerror(errno));
    return ReceiveStatus::error;
  }
  std::array<std::uint8_t, kSocketCanFdFrameSize> buf;
  const ssize_t n = ::read(fd_, buf.data(), buf.size());
  if (n < 0) {
    error_ = Status(StatusCode::unavailable, std::string("read: ") + std::strerror(errno));
    return ReceiveStatus::error;
  }
  auto f = from_socketcan(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)));
  if (!f) {
    error_ = f.error();
    return ReceiveStatus::error;
  }
  *frame = *f;
  if (time_ns)
    *time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                   std::chrono::steady_clock::now().time_since_epoch()).count();
  return ReceiveStatus::frame;
}

}  // namespace fsd::can
