// SPDX-License-Identifier: MIT
// 10^6 mutated candump lines never crash and every rejection names a column on the line.
// Built with -O2 (tests/can/CMakeLists.txt) so it stays fast in Debug and under ASan.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "fsd/can/candump.hpp"

namespace fsd::can {
namespace {

TEST(CandumpMutation, MillionMutatedLinesNeverCrash) {
  const std::string seeds[] = {
      "(1436509052.249713) vcan0 123#DEADBEEF",
      "(0.000100) can0 12345678##3112233445566778899AABBCC",
      "can0 1F334455#R5",
      "can0 123#1122334455667788_C",
      "  vcan0  123   [4]  DE AD BE EF",
      " (2.5)  vcan0  RX B E  123  [12]  01 02 03 04 05 06 07 08 09 0A 0B 0C",
      "  vcan0  321   [3]  remote request",
  };
  const char alphabet[] = "0123456789ABCDEFabcdefxR#_.()[] \t\r-+vcanRXTB\x80\xFF";
  std::mt19937_64 rng(1);
  std::size_t accepted = 0, rejected = 0;
  LogRecord r;
  LineError e;
  std::string line;
  for (int n = 0; n < 1000000; ++n) {
    line = seeds[rng() % std::size(seeds)];
    const int edits = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < edits && !line.empty(); ++k) {
      const std::size_t at = rng() % line.size();
      switch (rng() % 4) {
        case 0: line[at] = alphabet[rng() % (sizeof alphabet - 1)]; break;
        case 1: line.erase(at, 1 + rng() % 4); break;
        case 2: line.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]); break;
        default: line.resize(at); break;
      }
    }
    if (parse_candump_line(line, &r, &e)) {
      ++accepted;
      ASSERT_TRUE(is_valid(r.frame)) << line;
    } else {
      ++rejected;
      ASSERT_GE(e.column, 1u) << line;
      ASSERT_LE(e.column, line.size() + 1) << line;
      ASSERT_NE(e.message[0], '\0') << line;
    }
  }
  EXPECT_GT(accepted, 10000u);
  EXPECT_GT(rejected, 100000u);
}

}  // namespace
}  // namespace fsd::can
