// SPDX-License-Identifier: MIT
// Signal codec: the byte-wise extractor against a naive bit-by-bit decoder written from
// the DBC definition, scaling, encode -> decode round trips and multiplexing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "alloc_counter.hpp"
#include "data_path.hpp"
#include "fsd/can/candump.hpp"
#include "fsd/can/codec.hpp"

namespace fsd::can {
namespace {

// The DBC definition, one bit at a time: Intel bits go up from the start (LSB); Motorola
// starts at the MSB and continues at bit 7 of the next byte after bit 0.
std::uint64_t naive_raw(const std::uint8_t* d, const Signal& s) {
  std::uint64_t raw = 0;
  unsigned pos = s.start_bit;
  for (unsigned i = 0; i < s.length; ++i) {
    const std::uint64_t bit = (d[pos / 8] >> (pos % 8)) & 1u;
    if (s.byte_order == ByteOrder::little_endian) {
      raw |= bit << i;
      ++pos;
    } else {
      raw = (raw << 1) | bit;
      pos = (pos % 8 == 0) ? pos + 15 : pos - 1;
    }
  }
  return raw;
}

std::int64_t naive_signed(std::uint64_t raw, unsigned len) {
  if (len == 64) {
    std::int64_t v;
    std::memcpy(&v, &raw, sizeof v);
    return v;
  }
  // Move the sign bit to bit 63, then shift back arithmetically (defined in C++20).
  return static_cast<std::int64_t>(raw << (64 - len)) >> (64 - len);
}

Signal make(unsigned start, unsigned len, ByteOrder o, bool is_signed = false) {
  Signal s;
  s.name = "s";
  s.start_bit = static_cast<std::uint16_t>(start);
  s.length = static_cast<std::uint16_t>(len);
  s.byte_order = o;
  s.is_signed = is_signed;
  return s;
}

TEST(Codec, KnownLayouts) {
  const std::uint8_t d[8] = {0x04, 0xD2, 0xAB, 0xCD, 0x12, 0x34, 0x56, 0x78};
  EXPECT_EQ(extract_raw(d, make(7, 16, ByteOrder::big_endian)), 0x04D2u);   // bytes 0..1, MSB first
  EXPECT_EQ(extract_raw(d, make(0, 16, ByteOrder::little_endian)), 0xD204u);
  EXPECT_EQ(extract_raw(d, make(3, 12, ByteOrder::big_endian)), 0x4D2u);    // low nibble of byte 0 + byte 1
  EXPECT_EQ(extract_raw(d, make(4, 8, ByteOrder::little_endian)), 0x20u);   // high nibble 0 + low nibble 2
  EXPECT_EQ(extract_raw(d, make(0, 64, ByteOrder::little_endian)), 0x78563412CDABD204u);
  EXPECT_EQ(extract_raw(d, make(7, 64, ByteOrder::big_endian)), 0x04D2ABCD12345678u);
  EXPECT_EQ(extract_raw(d, make(17, 1, ByteOrder::little_endian)), 1u);     // 0xAB bit 1
  EXPECT_EQ(extract_raw(d, make(18, 1, ByteOrder::big_endian)), 0u);        // 0xAB bit 2
}

TEST(Codec, TenThousandRandomSignalsBitExactAgainstNaiveDecoder) {
  std::mt19937_64 rng(20211);
  constexpr std::size_t kLengths[] = {1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  std::vector<std::uint16_t> bits;
  int checked = 0;
  while (checked < 10000) {
    const std::size_t bytes = kLengths[rng() % std::size(kLengths)];
    const unsigned len = 1 + static_cast<unsigned>(rng() % 64);
    Signal s = make(static_cast<unsigned>(rng() % (bytes * 8)), len,
                    rng() % 2 ? ByteOrder::big_endian : ByteOrder::little_endian, rng() % 2);
    if (!signal_bits(s, bytes, &bits)) continue;  // does not fit: parse_dbc rejects it
    std::uint8_t data[64];
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    const std::span<const std::uint8_t> payload(data, bytes);
    const std::uint64_t want = naive_raw(data, s);
    ASSERT_EQ(extract_raw(payload, s), want) << "start " << s.start_bit << " len " << len;
    const double phys = raw_to_physical(s, want);
    const double expect = s.is_signed ? static_cast<double>(naive_signed(want, len)) : static_cast<double>(want);
    ASSERT_EQ(phys, expect);
    // Writing a fresh raw value changes exactly the signal's bits.
    std::uint8_t copy[64];
    std::memcpy(copy, data, sizeof copy);
    const std::uint64_t v = rng() & (len == 64 ? ~0ull : (1ull << len) - 1);
    insert_raw(std::span<std::uint8_t>(copy, bytes), s, v);
    ASSERT_EQ(naive_raw(copy, s), v);
    std::vector<bool> mine(bytes * 8, false);
    for (auto b : bits) mine[b] = true;
    for (std::size_t b = 0; b < bytes * 8; ++b)
      if (!mine[b]) {
        ASSERT_EQ((copy[b / 8] >> (b % 8)) & 1, (data[b / 8] >> (b % 8)) & 1);
      }
    ++checked;
  }
}

TEST(Codec, ScalingSignedAndFloat) {
  Signal s = make(0, 16, ByteOrder::little_endian, true);
  s.factor = 0.01;
  s.offset = -1.0;
  EXPECT_DOUBLE_EQ(raw_to_physical(s, 0xFFFF), -1.01);
  EXPECT_DOUBLE_EQ(raw_to_physical(s, 0x7FFF), 326.67);
  auto raw = physical_to_raw(s, 12.344);  // nearest step
  ASSERT_TRUE(raw);
  EXPECT_EQ(*raw, 1334u);
  EXPECT_EQ(physical_to_raw(s, 400.0).error().code(), StatusCode::out_of_range);
  EXPECT_EQ(physical_to_raw(s, std::nan("")).error().code(), StatusCode::invalid_argument);
  s.minimum = 0.0;
  s.maximum = 100.0;
  EXPECT_EQ(physical_to_raw(s, 100.5).error().code(), StatusCode::out_of_range);
  EXPECT_TRUE(physical_to_raw(s, 100.5, /*check_limits=*/false));

  Signal f = make(0, 32, ByteOrder::little_endian);
  f.value_type = ValueType::float32;
  auto fr = physical_to_raw(f, 1.5);
  ASSERT_TRUE(fr);
  EXPECT_EQ(*fr, 0x3FC00000u);
  EXPECT_EQ(raw_to_physical(f, 0x3FC00000u), 1.5);
  Signal d = make(0, 64, ByteOrder::little_endian);
  d.value_type = ValueType::float64;
  EXPECT_EQ(raw_to_physical(d, *physical_to_raw(d, -2.25)), -2.25);

  Signal u = make(0, 64, ByteOrder::little_endian);
  EXPECT_EQ(raw_to_physical(u, ~0ull), 18446744073709551615.0);
  EXPECT_EQ(physical_to_raw(u, 1.9e19).error().code(), StatusCode::out_of_range);
  EXPECT_EQ(physical_to_raw(u, -1.0).error().code(), StatusCode::out_of_range);
}

const Database& car() {
  static const Database db = [] {
    auto r = read_dbc_file(fsd::testing::data_path("can/fsd.dbc").string());
    if (!r) throw std::runtime_error(r.error().message());
    return std::move(*r);
  }();
  return db;
}

TEST(Codec, EncodeDecodeRoundTripsEveryCarMessage) {
  std::mt19937_64 rng(7);
  for (const Message& m : car().messages) {
    for (int rep = 0; rep < 200; ++rep) {
      std::vector<NamedValue> values;
      std::vector<double> want(m.signals.size(), std::nan(""));
      const std::uint64_t page = m.is_multiplexed() ? rng() % 2 : 0;
      for (std::size_t k = 0; k < m.signals.size(); ++k) {
        const Signal& s = m.signals[k];
        if (s.mux_switch >= 0 && s.mux_values[0].low != page) continue;
        double v = s.is_multiplexor ? static_cast<double>(page)
                                    : std::uniform_real_distribution<double>(s.minimum, s.maximum)(rng);
        v = std::round((v - s.offset) / s.factor) * s.factor + s.offset;  // on the grid
        v = std::clamp(v, s.minimum, s.maximum);
        want[k] = v;
        values.push_back({s.name, v});
      }
      auto f = encode_message(m, values);
      ASSERT_TRUE(f) << m.name << ": " << f.error().message();
      EXPECT_EQ(f->id, m.id);
      EXPECT_EQ(f->extended, m.extended);
      EXPECT_EQ(f->length, m.length);
      std::vector<SignalValue> out;
      ASSERT_TRUE(decode_message(m, *f, &out).ok());
      EXPECT_EQ(out.size(), values.size());
      for (const SignalValue& v : out) {
        const Signal& s = m.signals[static_cast<std::size_t>(v.signal)];
        EXPECT_NEAR(v.physical, want[static_cast<std::size_t>(v.signal)], std::abs(s.factor) * 1e-6)
            << m.name << "." << s.name;
      }
    }
  }
}

TEST(Codec, MultiplexedMessageDecodesOnlyTheSelectedPage) {
  const Message& m = *car().find_message("DCU_Diagnostics");
  const NamedValue page1[] = {{"Diag_Page", 1}, {"Diag_SLAM_Particles", 500}, {"Diag_EKF_Mode", 2}};
  auto f = encode_message(m, page1);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->data[0], 1);
  EXPECT_EQ(f->data[1], 0xF4);
  EXPECT_EQ(f->data[2], 0x01);
  EXPECT_EQ(f->data[3], 2);
  std::vector<SignalValue> out;
  ASSERT_TRUE(decode_message(m, *f, &out).ok());
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(m.signals[static_cast<std::size_t>(out[2].signal)].name, "Diag_EKF_Mode");
  EXPECT_EQ(value_name(m.signals[static_cast<std::size_t>(out[2].signal)], out[2].raw), "KINEMATIC");
  const NamedValue wrong[] = {{"Diag_Page", 0}, {"Diag_SLAM_Particles", 500}};
  EXPECT_EQ(encode_message(m, wrong).error().code(), StatusCode::invalid_argument);
  const NamedValue unknown[] = {{"Nope", 1}};
  EXPECT_EQ(encode_message(m, unknown).error().code(), StatusCode::not_found);
  const NamedValue twice[] = {{"Diag_Page", 0}, {"Diag_Page", 0}};
  EXPECT_EQ(encode_message(m, twice).error().code(), StatusCode::invalid_argument);
}

TEST(Codec, DecodeIsAllocationFreeAndRejectsShortFrames) {
  const Message& m = *car().find_message("GSS_Velocity");
  Frame f;
  f.id = m.id;
  f.length = 8;
  f.data[0] = 0x04;
  f.data[1] = 0xD2;
  std::vector<SignalValue> out;
  out.reserve(m.signals.size());
  double sum = 0.0;
  {
    fsd::testing::AllocationCounter counter;
    for (int i = 0; i < 1000; ++i) {
      (void)decode_message(m, f, &out);
      sum += out[0].physical;
    }
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_NEAR(sum, 1000 * 12.34, 1e-6);
  f.length = 4;
  EXPECT_EQ(decode_message(m, f, &out).code(), StatusCode::invalid_argument);
}

// A remote frame ("100#R8" in a candump log) asks for the message; its 8 bytes of length
// carry no data and must not come out as all-zero signal values.
TEST(Codec, RemoteFrameIsNotDecodedAsData) {
  auto db = read_dbc_file(fsd::testing::data_path("can/fsd.dbc").string());
  ASSERT_TRUE(db) << db.error().message();
  const Message& m = *db->find_message("GSS_Velocity");
  LogRecord r;
  LineError e;
  ASSERT_TRUE(parse_candump_line("(1.0) can0 100#R8", &r, &e)) << e.message;
  ASSERT_TRUE(r.frame.rtr);
  ASSERT_EQ(db->find_message(r.frame.id, r.frame.extended), &m);
  std::vector<SignalValue> out{{0, 1, 1.0}};
  EXPECT_EQ(decode_message(m, r.frame, &out).code(), StatusCode::invalid_argument);
  EXPECT_TRUE(out.empty());
  r.frame.rtr = false;  // the same bytes as a data frame decode
  EXPECT_TRUE(decode_message(m, r.frame, &out).ok());
  EXPECT_EQ(out.size(), m.signals.size());
}

}  // namespace
}  // namespace fsd::can
