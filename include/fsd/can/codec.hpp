// SPDX-License-Identifier: MIT
#pragma once
// Frames <-> physical values for the signals of a DBC message.
//
// Raw bits are read a byte at a time (not bit by bit): Intel signals run from the start
// bit towards higher bits and bytes; Motorola signals start at their most significant bit
// and continue in the next byte at bit 7 (DBC "sawtooth" numbering). extract_raw and
// insert_raw assume the signal fits the payload (signal_fits); decode_message and
// encode_message check it, since a leniently parsed DBC may hold signals that do not.
#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "fsd/can/dbc.hpp"
#include "fsd/can/frame.hpp"
#include "fsd/core/status.hpp"

namespace fsd::can {

/// Bit positions (Intel numbering: byte * 8 + bit, bit 0 = LSB) the signal occupies, from
/// its least significant bit up; returns false when a bit would fall outside `length_bytes`.
bool signal_bits(const Signal& s, std::size_t length_bytes, std::vector<std::uint16_t>* bits);

/// Whether every bit of `s` lies in the first `length_bytes` bytes: signal_bits' answer in O(1).
constexpr bool signal_fits(const Signal& s, std::size_t length_bytes) noexcept {
  if (s.length == 0 || s.length > 64) return false;
  if (s.byte_order == ByteOrder::little_endian) return std::size_t{s.start_bit} + s.length <= 8 * length_bytes;
  // Motorola: the start byte holds the bits from the start bit down to bit 0, then whole bytes.
  const unsigned in_first = s.start_bit % 8u + 1u;
  const std::size_t more = s.length > in_first ? (s.length - in_first + 7u) / 8u : 0u;
  return s.start_bit / 8u + more < length_bytes;
}

/// The raw (unsigned, unscaled) bits of `s` in `data`.
inline std::uint64_t extract_raw(std::span<const std::uint8_t> data, const Signal& s) noexcept {
  const unsigned len = s.length;
  const std::uint64_t mask = len >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << len) - 1;
  std::size_t byte = s.start_bit / 8u;
  const unsigned bit = s.start_bit % 8u;
  if (s.byte_order == ByteOrder::little_endian) {
    std::uint64_t raw = data[byte] >> bit;
    unsigned got = 8u - bit;
    while (got < len) {
      raw |= std::uint64_t{data[++byte]} << got;
      got += 8u;
    }
    return raw & mask;
  }
  // Motorola: the first byte holds the bit+1 most significant bits.
  const unsigned first = bit + 1u;
  std::uint64_t raw = data[byte] & ((1u << first) - 1u);
  if (len <= first) return (raw >> (first - len)) & mask;
  unsigned remaining = len - first;
  while (remaining >= 8u) {
    raw = (raw << 8) | data[++byte];
    remaining -= 8u;
  }
  if (remaining > 0) raw = (raw << remaining) | (std::uint64_t{data[++byte]} >> (8u - remaining));
  return raw & mask;
}

/// Writes the low `s.length` bits of `raw` into `data`, leaving other bits untouched.
inline void insert_raw(std::span<std::uint8_t> data, const Signal& s, std::uint64_t raw) noexcept {
  unsigned pos = s.start_bit;
  const unsigned len = s.length;
  if (s.byte_order == ByteOrder::little_endian) {
    for (unsigned i = 0; i < len; ++i, ++pos) {
      const auto b = static_cast<std::uint8_t>(1u << (pos % 8u));
      if ((raw >> i) & 1u) data[pos / 8u] |= b; else data[pos / 8u] &= static_cast<std::uint8_t>(~b);
    }
    return;
  }
  for (unsigned i = len; i-- > 0;) {  // MSB first
    const auto b = static_cast<std::uint8_t>(1u << (pos % 8u));
    if ((raw >> i) & 1u) data[pos / 8u] |= b; else data[pos / 8u] &= static_cast<std::uint8_t>(~b);
    pos = (pos % 8u == 0) ? pos + 15u : pos - 1u;
  }
}

/// Raw bits -> physical value (sign extension, IEEE floats, factor and offset).
double raw_to_physical(const Signal& s, std::uint64_t raw) noexcept;

/// The raw bits whose physical value is nearest `physical`; out_of_range when it does not
/// fit the signal's bits (or lies outside [minimum, maximum] when `check_limits`),
/// invalid_argument for NaN/Inf on an integer signal.
Expected<std::uint64_t> physical_to_raw(const Signal& s, double physical, bool check_limits = true);

inline double decode_signal(std::span<const std::uint8_t> data, const Signal& s) noexcept {
  return raw_to_physical(s, extract_raw(data, s));
}

/// The name a value table gives `raw`, or empty.
std::string_view value_name(const Signal& s, std::uint64_t raw) noexcept;

struct SignalValue {
  int signal = -1;           ///< index into Message::signals
  std::uint64_t raw = 0;
  double physical = 0.0;
};

/// Decodes the signals of `m` present in `frame` (multiplexed signals only when their
/// switch selects them, signals only when they fit the frame) into `out`, which is cleared
/// first; allocation-free once `out` has capacity for all signals. Fails (invalid_argument,
/// no message text) for a remote frame, which carries no data, and when the frame is
/// shorter than the message.
Status decode_message(const Message& m, const Frame& frame, std::vector<SignalValue>* out) noexcept;

struct NamedValue {
  std::string_view name;
  double physical = 0.0;
};

/// Builds a frame of `m` from physical values. Unnamed signals are raw 0; multiplexed
/// signals must be selected by the values given for their switches. A CAN FD message whose
/// length is no FD length (lenient DBC) is padded with zeros to the next one; a named
/// signal that does not fit the message is an error.
Expected<Frame> encode_message(const Message& m, std::span<const NamedValue> values,
                               bool check_limits = true);

}  // namespace fsd::can
