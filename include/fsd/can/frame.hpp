// SPDX-License-Identifier: MIT
#pragma once
// One CAN or CAN FD frame as it travels on the bus, independent of any transport.
#include <array>
#include <cstdint>
#include <span>

namespace fsd::can {

/// Largest payload of a CAN FD frame; classic CAN carries at most 8 bytes.
inline constexpr std::size_t kMaxFdLength = 64;
inline constexpr std::size_t kMaxClassicLength = 8;
inline constexpr std::uint32_t kMaxStandardId = 0x7FF;
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;

/// Payload lengths a CAN FD frame can have: a DLC of 9..15 maps to 12..64 bytes.
constexpr bool is_valid_fd_length(std::size_t n) noexcept {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}
/// DLC (0..15) to payload length in bytes (CAN FD table; 0..8 are identical for classic CAN).
constexpr std::size_t dlc_to_length(std::uint8_t dlc) noexcept {
  constexpr std::uint8_t kTable[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  return kTable[dlc & 0x0F];
}
/// Smallest DLC whose payload holds `length` bytes (lengths above 64 give 15).
constexpr std::uint8_t length_to_dlc(std::size_t length) noexcept {
  for (std::uint8_t dlc = 0; dlc < 15; ++dlc)
    if (dlc_to_length(dlc) >= length) return dlc;
  return 15;
}

struct Frame {
  std::uint32_t id = 0;       ///< 11-bit or 29-bit identifier, without flag bits
  bool extended = false;      ///< 29-bit identifier
  bool fd = false;            ///< CAN FD frame (payload up to 64 bytes)
  bool rtr = false;           ///< remote transmission request (classic CAN only)
  bool brs = false;           ///< CAN FD bit-rate switch
  bool esi = false;           ///< CAN FD error state indicator
  std::uint8_t length = 0;    ///< payload bytes (0..8 classic, FD lengths up to 64)
  std::uint8_t raw_dlc = 0;   ///< classic CAN DLC 9..15 when length is 8 ("len8_dlc"), else 0
  std::array<std::uint8_t, kMaxFdLength> data{};

  std::span<const std::uint8_t> payload() const noexcept { return {data.data(), length}; }
  std::span<std::uint8_t> payload() noexcept { return {data.data(), length}; }

  friend bool operator==(const Frame& a, const Frame& b) noexcept {
    if (a.id != b.id || a.extended != b.extended || a.fd != b.fd || a.rtr != b.rtr ||
        a.brs != b.brs || a.esi != b.esi || a.length != b.length || a.raw_dlc != b.raw_dlc)
      return false;
    for (std::size_t i = 0; i < a.length; ++i)
      if (a.data[i] != b.data[i]) return false;
    return true;
  }
};

/// Whether the frame's fields are consistent (id range, FD length, no RTR on FD).
constexpr bool is_valid(const Frame& f) noexcept {
  if (f.id > (f.extended ? kMaxExtendedId : kMaxStandardId)) return false;
  if (f.fd) return !f.rtr && f.raw_dlc == 0 && is_valid_fd_length(f.length);
  if (f.brs || f.esi) return false;
  if (f.raw_dlc != 0 && (f.length != 8 || f.raw_dlc < 9 || f.raw_dlc > 15)) return false;
  return f.length <= kMaxClassicLength;
}

}  // namespace fsd::can
