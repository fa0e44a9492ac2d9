// SPDX-License-Identifier: MIT
// candump reader and writer: every form can-utils prints, errors with columns, round trips.
#include <gtest/gtest.h>

#include <random>

#include "alloc_counter.hpp"
#include "fsd/can/candump.hpp"

namespace fsd::can {
namespace {

LogRecord parse_ok(std::string_view line) {
  LogRecord r;
  LineError e;
  EXPECT_TRUE(parse_candump_line(line, &r, &e)) << line << " -> col " << e.column << ": " << e.message;
  return r;
}

LineError parse_bad(std::string_view line) {
  LogRecord r;
  LineError e;
  EXPECT_FALSE(parse_candump_line(line, &r, &e)) << line;
  return e;
}

TEST(Candump, LogFileForm) {
  const LogRecord r = parse_ok("(1436509052.249713) vcan0 123#DEADBEEF");
  EXPECT_TRUE(r.has_timestamp);
  EXPECT_EQ(r.time_ns, 1436509052249713000);
  EXPECT_EQ(r.interface_name(), "vcan0");
  EXPECT_EQ(r.frame.id, 0x123u);
  EXPECT_FALSE(r.frame.extended);
  ASSERT_EQ(r.frame.length, 4);
  EXPECT_EQ(r.frame.data[0], 0xDE);
  EXPECT_EQ(r.frame.data[3], 0xEF);
  EXPECT_EQ(format_candump_line(r), "(1436509052.249713) vcan0 123#DEADBEEF");
}

TEST(Candump, ExtendedRemoteFdAndDottedForms) {
  LogRecord r = parse_ok("(0.5) can1 1F334455#R");
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x1F334455u);
  EXPECT_TRUE(r.frame.rtr);
  EXPECT_EQ(r.time_ns, 500000000);
  EXPECT_EQ(parse_ok("can0 00000123#").frame.extended, true);  // 8 digits: extended
  EXPECT_EQ(parse_ok("can0 123#R3").frame.length, 3);
  r = parse_ok("can0 123#11.22.33");
  EXPECT_EQ(r.frame.length, 3);
  EXPECT_EQ(r.frame.data[2], 0x33);
  r = parse_ok("can0 123#1122334455667788_C");
  EXPECT_EQ(r.frame.raw_dlc, 12);
  EXPECT_EQ(format_candump_line(r), "can0 123#1122334455667788_C");
  r = parse_ok("(12.000001) can0 123##3112233445566778899AABBCC");
  EXPECT_TRUE(r.frame.fd);
  EXPECT_TRUE(r.frame.brs);
  EXPECT_TRUE(r.frame.esi);
  EXPECT_EQ(r.frame.length, 12);
  EXPECT_EQ(format_candump_line(r), "(12.000001) can0 123##3112233445566778899AABBCC");
  r = parse_ok("(1.000000001) can0 7FF#\r");  // nanoseconds, CR of a Windows file
  EXPECT_EQ(r.time_ns, 1000000001);
  EXPECT_EQ(r.frame.length, 0);
  EXPECT_EQ(format_candump_line(r), "(1.000000001) can0 7FF#");
  EXPECT_EQ(parse_ok("(1.0) can0 123#11 R").frame.length, 1);  // direction flag
}

TEST(Candump, ScreenForms) {
  LogRecord r = parse_ok("  vcan0  123   [4]  DE AD BE EF");
  EXPECT_EQ(r.frame.length, 4);
  EXPECT_EQ(r.frame.data[1], 0xAD);
  EXPECT_FALSE(r.has_timestamp);
  r = parse_ok(" (1436509052.249713)  vcan0  12345678   [2]  01 02");
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x12345678u);
  r = parse_ok("  vcan0  123  [12]  01 02 03 04 05 06 07 08 09 0A 0B 0C");
  EXPECT_TRUE(r.frame.fd);
  EXPECT_EQ(r.frame.data[11], 0x0C);
  r = parse_ok("  vcan0  321   [3]  remote request");
  EXPECT_TRUE(r.frame.rtr);
  EXPECT_EQ(r.frame.length, 3);
  r = parse_ok("  vcan0  RX B -  123  [12]  01 02 03 04 05 06 07 08 09 0A 0B 0C");
  EXPECT_EQ(r.frame.length, 12);
  r = parse_ok("  can0  TX - -  123   [1]  FF");
  EXPECT_EQ(r.frame.data[0], 0xFF);
}

TEST(Candump, ErrorsNameTheColumn) {
  struct Case {
    const char* line;
    std::size_t column;
    const char* contains;
  };
  const Case cases[] = {
      {"(1.5 can0 123#11", 5, "')'"},
      {"(1.) can0 123#11", 4, "fraction"},
      {"(x) can0 123#11", 2, "seconds"},
      {"(143650949713) vcan0 123#11", 12, "timestamp too large"},  // found by the fuzzer
      {"(1.0) can0 12G#11", 14, "hexadecimal CAN id"},
      {"(1.0) can0 123#1", 16, "odd number"},
      {"(1.0) can0 123#112233445566778899", 32, "more than 8 data bytes"},
      {"(1.0) can0 123##0112233445566778899", 18, "CAN FD length"},
      {"(1.0) can0 123##9112233", 17, "CAN FD flags"},
      {"(1.0) can0 3FFFFFFFF#11", 20, "longer than 8 hex digits"},
      {"(1.0) can0 3FFFFFFF#11", 12, "above 0x1FFFFFFF"},
      {"(1.0) can0 123#11 extra", 19, "unexpected text"},
      {"(1.0) can0", 11, "expected a frame"},
      {"(1.0) 123#11", 7, "interface name before the frame"},
      {"(1.0) can0 123#R9", 17, "DLC must be 0..8"},
      {"(1.0) can0 123#1122_9", 21, "needs 8 data bytes"},
      {"  vcan0  123   [4]  DE AD BE", 29, "fewer data bytes"},
      {"  vcan0  123   [9]  DE", 19, "CAN FD length"},
      {"  vcan0  123   4  DE", 16, "'['"},
      {"  vcan0  123   [2]  DEAD", 21, "two hex digits"},
      {"(1.0) averyveryverylonginterface 123#11", 7, "longer than 16"},
  };
  for (const Case& c : cases) {
    const LineError e = parse_bad(c.line);
    EXPECT_EQ(e.column, c.column) << c.line << ": " << e.message;
    EXPECT_NE(std::string(e.message).find(c.contains), std::string::npos) << c.line << ": " << e.message;
  }
}

TEST(Candump, LogWithBadLinesKeepsTheGoodOnesAndNumbersTheBad) {
  const CandumpLog log = parse_candump(
      "(1.0) can0 100#01\r\n\r\n(1.1) can0 100#0\r\n(1.2) can0 101#0203\r\ngarbage\r\n");
  ASSERT_EQ(log.records.size(), 2u);
  EXPECT_EQ(log.record_lines, (std::vector<std::size_t>{1, 4}));
  ASSERT_EQ(log.errors.size(), 2u);
  EXPECT_EQ(log.errors[0].line, 3u);
  EXPECT_EQ(log.errors[0].column, 16u);
  EXPECT_EQ(log.errors[1].line, 5u);
  EXPECT_EQ(log.errors[1].to_string("x.log"), "x.log:5:8: expected a frame after the interface");
}

TEST(Candump, RandomFramesRoundTripThroughTheWriter) {
  std::mt19937_64 rng(5);
  constexpr std::uint8_t kFd[] = {0, 1, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int n = 0; n < 20000; ++n) {
    LogRecord r;
    r.has_timestamp = rng() % 4 != 0;
    r.time_ns = static_cast<std::int64_t>(rng() % 4000000000000000000ull);
    if (rng() % 2) r.time_ns -= r.time_ns % 1000;
    (void)r.set_interface(rng() % 2 ? "can0" : "vcan12");
    Frame& f = r.frame;
    f.extended = rng() % 2;
    f.id = static_cast<std::uint32_t>(rng() % (f.extended ? kMaxExtendedId + 1ull : kMaxStandardId + 1ull));
    const int kind = static_cast<int>(rng() % 4);
    if (kind == 0) {
      f.fd = true;
      f.brs = rng() % 2;
      f.esi = rng() % 2;
      f.length = kFd[rng() % std::size(kFd)];
    } else if (kind == 1) {
      f.rtr = true;
      f.length = static_cast<std::uint8_t>(rng() % 9);
    } else {
      f.length = static_cast<std::uint8_t>(rng() % 9);
      if (f.length == 8 && rng() % 3 == 0) f.raw_dlc = static_cast<std::uint8_t>(9 + rng() % 7);
    }
    if (!f.rtr)
      for (std::size_t k = 0; k < f.length; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
    ASSERT_TRUE(is_valid(f));
    const std::string line = format_candump_line(r);
    LogRecord back;
    LineError e;
    ASSERT_TRUE(parse_candump_line(line, &back, &e)) << line << ": " << e.message;
    ASSERT_EQ(back.frame, f) << line;
    ASSERT_EQ(back.has_timestamp, r.has_timestamp);
    if (r.has_timestamp) {
      ASSERT_EQ(back.time_ns, r.time_ns) << line;
    }
    ASSERT_EQ(back.interface_name(), r.interface_name());
  }
}

TEST(Candump, LineParserIsAllocationFree) {
  LogRecord r;
  LineError e;
  std::size_t ok = 0;
  fsd::testing::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) {
    ok += parse_candump_line("(1436509052.249713) vcan0 123#DEADBEEF", &r, &e);
    ok += parse_candump_line("  vcan0  123   [4]  DE AD BE", &r, &e);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(ok, 1000u);
}

}  // namespace
}  // namespace fsd::can
