// SPDX-License-Identifier: MIT
// Transports: the loopback bus, candump replay (timing and as fast as possible) and the
// SocketCAN framing (the socket itself needs kernel CAN support, which CI may not have).
#include <gtest/gtest.h>

#include <linux/can.h>

#include <cstring>
#include <thread>

#include "fsd/can/loopback.hpp"
#include "fsd/can/replay.hpp"
#include "fsd/can/socketcan.hpp"

namespace fsd::can {
namespace {

Frame frame(std::uint32_t id, std::uint8_t len = 2) {
  Frame f;
  f.id = id;
  f.length = len;
  for (std::size_t k = 0; k < len; ++k) f.data[k] = static_cast<std::uint8_t>(id + k);
  return f;
}

TEST(Loopback, DeliversToTheOtherEndpointsOnly) {
  auto bus = LoopbackBus::create();
  auto a = bus->open();
  auto b = bus->open();
  auto c = bus->open(/*echo=*/true);
  ASSERT_TRUE(a->send(frame(0x10)).ok());
  ASSERT_TRUE(c->send(frame(0x20)).ok());
  Frame got;
  using std::chrono::microseconds;
  EXPECT_EQ(a->receive(&got, microseconds(0)), ReceiveStatus::frame);
  EXPECT_EQ(got.id, 0x20u);
  EXPECT_EQ(a->receive(&got, microseconds(1000)), ReceiveStatus::timeout);  // no echo
  EXPECT_EQ(b->receive(&got, microseconds(0)), ReceiveStatus::frame);
  EXPECT_EQ(got, frame(0x10));
  EXPECT_EQ(b->receive(&got, microseconds(0)), ReceiveStatus::frame);
  EXPECT_EQ(got.id, 0x20u);
  EXPECT_EQ(c->receive(&got, microseconds(0)), ReceiveStatus::frame);
  EXPECT_EQ(got.id, 0x10u);
  EXPECT_EQ(c->receive(&got, microseconds(0)), ReceiveStatus::frame);  // its own, echoed
  EXPECT_EQ(got.id, 0x20u);
  Frame bad = frame(0x800);
  EXPECT_EQ(a->send(bad).code(), StatusCode::invalid_argument);
}

TEST(Loopback, WorksAcrossThreads) {
  auto bus = LoopbackBus::create();
  auto rx = bus->open();
  auto tx = bus->open();
  std::thread sender([&] {
    for (std::uint32_t i = 0; i < 1000; ++i) ASSERT_TRUE(tx->send(frame(i % 0x7FF)).ok());
  });
  Frame got;
  int n = 0;
  while (n < 1000 && rx->receive(&got, std::chrono::seconds(5)) == ReceiveStatus::frame) {
    ASSERT_EQ(got.id, static_cast<std::uint32_t>(n) % 0x7FF);  // in order
    ++n;
  }
  sender.join();
  EXPECT_EQ(n, 1000);
}

// A clock that only moves when the replay sleeps.
struct FakeClock {
  using time_point = std::chrono::steady_clock::time_point;
  std::vector<std::int64_t>* sleeps;
  time_point t{};
  time_point now() const { return t; }
  void sleep_until(time_point until) {
    sleeps->push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(until.time_since_epoch()).count());
  }
};

std::vector<LogRecord> records(std::initializer_list<double> times_s) {
  std::vector<LogRecord> v;
  std::uint32_t id = 1;
  for (double t : times_s) {
    LogRecord r;
    r.has_timestamp = t >= 0;
    r.time_ns = static_cast<std::int64_t>(t * 1e9);
    r.frame = frame(id++);
    v.push_back(r);
  }
  return v;
}

TEST(Replay, OriginalTimingScaledAndNeverBackwards) {
  const auto log = records({100.0, 100.5, 101.0, 100.8, -1, 102.0});
  std::vector<std::int64_t> sleeps;
  std::vector<std::uint32_t> ids;
  ReplayOptions o;
  o.speed = 2.0;
  ASSERT_TRUE(replay(log, [&](const LogRecord& r) { ids.push_back(r.frame.id); return Status::ok_status(); },
                     o, FakeClock{&sleeps}).ok());
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{1, 2, 3, 4, 5, 6}));
  // Due times relative to the start, halved by speed 2; the older 100.8 and the record
  // without a time stamp are due at once after 101.0.
  EXPECT_EQ(sleeps, (std::vector<std::int64_t>{0, 250000000, 500000000, 500000000, 500000000, 1000000000}));
}

TEST(Replay, AsFastAsPossibleAndStopsOnSinkError) {
  const auto log = records({1.0, 50.0, 99.0});
  std::vector<std::int64_t> sleeps;
  ReplayOptions o;
  o.original_timing = false;
  int n = 0;
  const Status s = replay(log, [&](const LogRecord&) {
    return ++n == 2 ? Status(StatusCode::unavailable, "bus off") : Status::ok_status();
  }, o, FakeClock{&sleeps});
  EXPECT_EQ(s.code(), StatusCode::unavailable);
  EXPECT_EQ(n, 2);
  EXPECT_TRUE(sleeps.empty());
  o.speed = 0.0;
  EXPECT_EQ(replay(log, [](const LogRecord&) { return Status::ok_status(); }, o).code(),
            StatusCode::invalid_argument);
}

TEST(Replay, TransportKeepsTheLogsTiming) {
  ReplayOptions o;
  // 200 ms apart, so that a loaded CI machine cannot make the "not yet due" check flaky.
  auto made = CandumpReplayTransport::create(records({5.000, 5.200, 5.400}), o);
  ASSERT_TRUE(made) << made.error().message();
  CandumpReplayTransport& t = **made;
  const auto start = std::chrono::steady_clock::now();
  Frame f;
  std::int64_t ts = 0;
  ASSERT_EQ(t.receive(&f, std::chrono::milliseconds(100), &ts), ReceiveStatus::frame);
  EXPECT_EQ(ts, 5000000000);
  EXPECT_EQ(t.receive(&f, std::chrono::milliseconds(5)), ReceiveStatus::timeout);  // due in 200 ms
  ASSERT_EQ(t.receive(&f, std::chrono::milliseconds(1000)), ReceiveStatus::frame);
  ASSERT_EQ(t.receive(&f, std::chrono::milliseconds(1000)), ReceiveStatus::frame);
  EXPECT_EQ(f.id, 3u);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(elapsed, 0.399);
  EXPECT_LT(elapsed, 3.0);
  EXPECT_EQ(t.receive(&f, std::chrono::milliseconds(1)), ReceiveStatus::closed);
  ASSERT_TRUE(t.send(frame(0x55)).ok());
  ASSERT_EQ(t.sent().size(), 1u);
  o.original_timing = false;
  auto made_fast = CandumpReplayTransport::create(records({0, 1000, 2000}), o);
  ASSERT_TRUE(made_fast) << made_fast.error().message();
  CandumpReplayTransport& fast = **made_fast;
  const auto s2 = std::chrono::steady_clock::now();
  int n = 0;
  while (fast.receive(&f, std::chrono::seconds(1)) == ReceiveStatus::frame) ++n;
  EXPECT_EQ(n, 3);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - s2).count(), 0.5);
}

// Impossible options are refused when the transport is made, naming the field; they used
// to be reported only by the first receive().
TEST(Replay, TransportRefusesInvalidOptionsAtCreation) {
  ReplayOptions o;
  o.speed = -2.0;
  auto t = CandumpReplayTransport::create(records({1.0}), o);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(t.error().message().find("speed"), std::string::npos) << t.error().message();
  EXPECT_FALSE(ReplaySchedule::create(o));
  o.speed = 0.5;
  EXPECT_TRUE(ReplaySchedule::create(o));
}

TEST(SocketCan, ClassicFramingMatchesTheKernelStruct) {
  Frame f = frame(0x1ABCDE, 5);
  f.extended = true;
  std::array<std::uint8_t, kSocketCanFdFrameSize> buf;
  ASSERT_EQ(to_socketcan(f, buf), kSocketCanFrameSize);
  can_frame k;
  std::memcpy(&k, buf.data(), sizeof k);
  EXPECT_EQ(k.can_id, 0x1ABCDEu | CAN_EFF_FLAG);
  EXPECT_EQ(k.len, 5);
  EXPECT_EQ(k.data[4], f.data[4]);
  auto back = from_socketcan(std::span<const std::uint8_t>(buf.data(), kSocketCanFrameSize));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, f);

  Frame r = frame(0x123, 4);
  r.rtr = true;
  ASSERT_EQ(to_socketcan(r, buf), kSocketCanFrameSize);
  std::memcpy(&k, buf.data(), sizeof k);
  EXPECT_EQ(k.can_id, 0x123u | CAN_RTR_FLAG);
  back = from_socketcan(std::span<const std::uint8_t>(buf.data(), kSocketCanFrameSize));
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->rtr);
  EXPECT_EQ(back->length, 4);
}

TEST(SocketCan, FdFramingAndRejects) {
  Frame f = frame(0x7FF, 48);
  f.fd = true;
  f.brs = true;
  std::array<std::uint8_t, kSocketCanFdFrameSize> buf;
  ASSERT_EQ(to_socketcan(f, buf), kSocketCanFdFrameSize);
  canfd_frame k;
  std::memcpy(&k, buf.data(), sizeof k);
  EXPECT_EQ(k.can_id, 0x7FFu);
  EXPECT_EQ(k.len, 48);
  EXPECT_EQ(k.flags & CANFD_BRS, CANFD_BRS);
  EXPECT_EQ(k.flags & CANFD_ESI, 0);
  auto back = from_socketcan(buf);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, f);

  f.length = 13;  // not an FD length
  EXPECT_EQ(to_socketcan(f, buf), 0u);
  k.len = 13;
  std::memcpy(buf.data(), &k, sizeof k);
  EXPECT_FALSE(from_socketcan(buf));
  EXPECT_FALSE(from_socketcan(std::span<const std::uint8_t>(buf.data(), 20)));
  can_frame e{};
  e.can_id = CAN_ERR_FLAG | 4;
  std::memcpy(buf.data(), &e, sizeof e);
  EXPECT_FALSE(from_socketcan(std::span<const std::uint8_t>(buf.data(), kSocketCanFrameSize)));
}

TEST(SocketCan, OpenFailsCleanlyWithoutTheInterface) {
  EXPECT_EQ(SocketCanTransport::open("").error().code(), StatusCode::invalid_argument);
  EXPECT_EQ(SocketCanTransport::open("a_name_far_too_long").error().code(), StatusCode::invalid_argument);
  auto t = SocketCanTransport::open("fsdnocan0");  // no such interface (or no CAN at all)
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().code(), StatusCode::unavailable);
}

}  // namespace
}  // namespace fsd::can
