// SPDX-License-Identifier: MIT
// CAN: decoding a frame (all signals of a message) with the byte-wise extractor vs a
// naive bit-by-bit decoder, and parsing candump lines.
#include <cstdint>
#include <random>
#include <vector>

#include "bench_ratio.hpp"
#include "fsd/can/candump.hpp"
#include "fsd/can/codec.hpp"

namespace {

using namespace fsd::can;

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

// A typical sensor message: four 16-bit signals, Intel or Motorola (names are not
// needed to decode, and assigning them trips GCC 12's false -Wrestrict at -O3).
Message message(ByteOrder order) {
  Message m;
  m.length = 8;
  for (unsigned k = 0; k < 4; ++k) {
    Signal s;
    s.length = 16;
    s.byte_order = order;
    s.start_bit = static_cast<std::uint16_t>(order == ByteOrder::little_endian ? 16 * k : 16 * k + 7);
    s.is_signed = true;
    s.factor = 0.01;
    m.signals.push_back(s);
  }
  return m;
}

Frame random_frame() {
  Frame f;
  f.length = 8;
  std::mt19937 rng(3);
  for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
  return f;
}

void BM_DecodeFrame(benchmark::State& state) {
  const Message m = message(state.range(0) ? ByteOrder::big_endian : ByteOrder::little_endian);
  Frame f = random_frame();
  std::vector<SignalValue> out;
  out.reserve(m.signals.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.data);
    (void)decode_message(m, f, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DecodeFrame)->Arg(0)->Arg(1);

void BM_DecodeFrameNaive(benchmark::State& state) {
  const Message m = message(state.range(0) ? ByteOrder::big_endian : ByteOrder::little_endian);
  Frame f = random_frame();
  std::vector<SignalValue> out;
  out.reserve(m.signals.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.data);
    out.clear();
    for (std::size_t k = 0; k < m.signals.size(); ++k) {
      const std::uint64_t raw = naive_raw(f.data.data(), m.signals[k]);
      out.push_back({static_cast<int>(k), raw, raw_to_physical(m.signals[k], raw)});
    }
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DecodeFrameNaive)->Arg(0)->Arg(1);
FSD_COMPARE("BM_DecodeFrame/0", "BM_DecodeFrameNaive/0");
FSD_COMPARE("BM_DecodeFrame/1", "BM_DecodeFrameNaive/1");

void BM_ParseCandumpLine(benchmark::State& state) {
  LogRecord r;
  LineError e;
  for (auto _ : state) {
    benchmark::DoNotOptimize(parse_candump_line("(1436509052.249713) vcan0 123#DEADBEEF11223344", &r, &e));
  }
}
BENCHMARK(BM_ParseCandumpLine);

}  // namespace

FSD_BENCHMARK_MAIN();
