// SPDX-License-Identifier: MIT
// LiveFrameSource: a capture thread over another source, newest frame only.
//
// The capture thread runs on its own schedule, so every test asserts what holds under
// any scheduling (frames handed out are real frames of the inner source, in capture
// order; captured = handed out + dropped + held; the last frame comes before the end),
// and the specific cases are made deterministic with a Gate: each inner next() is
// counted on entry and waits for a permit, so the test knows which frames the thread
// has published. Waits have 5 s caps as safety nets only; no result depends on timing.
#include "fsd/vision/live_frame_source.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace fsd::vision {
namespace {

using namespace std::chrono_literals;
constexpr auto kSafety = 5s;  // a cap for waits that end at once when the code is right

/// Controls when a GatedSource's next() returns: each call is counted on entry, then
/// waits for a permit (or the gate being open).
class Gate {
 public:
  void release(int n = 1) {
    {
      std::lock_guard<std::mutex> l(m_);
      permits_ += n;
    }
    cv_.notify_all();
  }
  void open() {
    {
      std::lock_guard<std::mutex> l(m_);
      open_ = true;
    }
    cv_.notify_all();
  }
  /// Called by the source.
  void pass() {
    std::unique_lock<std::mutex> l(m_);
    ++entered_;
    cv_.notify_all();
    cv_.wait(l, [&] { return open_ || permits_ > 0; });
    if (!open_) --permits_;
  }
  /// Until the source has entered next() n times: with the gate shut, the thread has then
  /// published every frame of the first n - 1 calls and waits in call n.
  bool wait_entered(int n) {
    std::unique_lock<std::mutex> l(m_);
    return cv_.wait_for(l, kSafety, [&] { return entered_ >= n; });
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  int permits_ = 0, entered_ = 0;
  bool open_ = false;
};

struct FakeOptions {
  std::shared_ptr<Gate> gate;  ///< null: no waiting
  int frames = -1;             ///< then end of stream; < 0: endless
  int fail_at = -1;            ///< call index that returns an error
  int throw_at = -1;           ///< call index that throws
  std::chrono::microseconds sleep{0};  ///< per call, a camera's frame period
};

/// Frame i: 4x4 px of grey level i % 256, time stamp 100 + i, written in place into one
/// buffer the source reuses (as the device source's capture buffer is).
class IndexedSource final : public FrameSource {
 public:
  explicit IndexedSource(FakeOptions o) : o_(std::move(o)) {}
  Status next(Frame& frame) override {
    if (o_.gate) o_.gate->pass();
    if (o_.sleep.count() > 0) std::this_thread::sleep_for(o_.sleep);
    const int i = calls_++;
    if (i == o_.throw_at) throw std::runtime_error("driver exploded");
    if (i == o_.fail_at) return Status(StatusCode::unavailable, "grab failed");
    if (o_.frames >= 0 && i >= o_.frames) return end_of_stream_status(describe());
    buffer_.create(4, 4, CV_8UC3);
    buffer_.setTo(cv::Scalar::all(i % 256));
    frame.image = buffer_;
    frame.timestamp_s = 100.0 + i;
    frame.sequence = static_cast<std::uint64_t>(i);
    return Status::ok_status();
  }
  std::string describe() const override { return "fake camera"; }

 private:
  FakeOptions o_;
  int calls_ = 0;
  cv::Mat buffer_;
};

/// The frame's index from its time stamp; -1 unless every pixel agrees with it.
int index_of(const Frame& f) {
  const int i = static_cast<int>(f.timestamp_s - 100.0);
  if (f.image.empty() || f.timestamp_s != 100.0 + i) return -1;
  double lo = 0, hi = 0;
  cv::minMaxLoc(f.image.reshape(1), &lo, &hi);
  return lo == i % 256 && hi == i % 256 ? i : -1;
}

/// The live source and the gate of its inner source: opens the gate before destroying
/// the source, whose destructor waits for the inner next() to return.
struct Rig {
  std::shared_ptr<Gate> gate = std::make_shared<Gate>();
  std::unique_ptr<LiveFrameSource> live;
  explicit Rig(FakeOptions o = {}) {
    o.gate = gate;
    auto l = LiveFrameSource::start(std::make_unique<IndexedSource>(o));
    EXPECT_TRUE(l) << l.error().message();
    if (l) live = std::move(*l);
  }
  ~Rig() {
    gate->open();
    live.reset();
  }
  /// next(), waiting for frame_ready() first (the safety cap ends a broken wait).
  Status next(Frame& f) {
    EXPECT_TRUE(live->wait_for_frame(kSafety));
    return live->next(f);
  }
};

void expect_consistent(const LiveFrameCounts& c) {
  EXPECT_EQ(c.captured, c.handed_out + c.dropped + (c.held ? 1u : 0u));
}

/// Reads until the stream stops: checks every frame is a real one, in capture order,
/// renumbered from 0; returns the indices and the final Status.
std::vector<int> drain(LiveFrameSource& live, Status* final_status) {
  std::vector<int> got;
  Frame f;
  while (true) {
    EXPECT_TRUE(live.wait_for_frame(kSafety));
    const Status s = live.next(f);
    if (!s.ok()) {
      *final_status = s;
      return got;
    }
    const int i = index_of(f);
    EXPECT_GE(i, 0) << "not a frame of the inner source";
    if (!got.empty()) {
      EXPECT_GT(i, got.back()) << "out of capture order";
    }
    EXPECT_EQ(f.sequence, got.size());
    got.push_back(i);
  }
}

TEST(LiveFrameSource, StartNeedsASource) {
  const auto r = LiveFrameSource::start(nullptr);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code(), StatusCode::invalid_argument);
}

TEST(LiveFrameSource, NothingIsReadyBeforeTheFirstCaptureAndNextDoesNotBlock) {
  Rig rig;
  ASSERT_TRUE(rig.gate->wait_entered(1));  // the thread waits in the first grab
  EXPECT_EQ(rig.live->describe(), "fake camera");
  EXPECT_FALSE(rig.live->frame_ready());
  Frame f;
  Status s = rig.live->next(f);  // returns at once although the inner source blocks
  EXPECT_EQ(s.code(), StatusCode::unavailable);
  EXPECT_EQ(s.message(), "fake camera: no new frame yet (ask frame_ready() first)");
  EXPECT_FALSE(rig.live->wait_for_frame(1ms));  // the gate is shut: false whatever the timing
  EXPECT_EQ(rig.live->counts().captured, 0u);

  rig.gate->release();
  ASSERT_TRUE(rig.live->wait_for_frame(kSafety));
  ASSERT_TRUE(rig.live->next(f).ok());
  EXPECT_EQ(index_of(f), 0);
  EXPECT_EQ(f.sequence, 0u);
  // Handed out, and the thread waits in the second grab: nothing new.
  EXPECT_FALSE(rig.live->frame_ready());
  EXPECT_EQ(rig.live->next(f).code(), StatusCode::unavailable);
  const auto c = rig.live->counts();
  EXPECT_EQ(c.captured, 1u);
  EXPECT_EQ(c.handed_out, 1u);
  EXPECT_EQ(c.dropped, 0u);
}

TEST(LiveFrameSource, OnlyTheNewestFrameIsKeptAndOlderOnesAreCountedAsDropped) {
  Rig rig;
  rig.gate->release(3);
  ASSERT_TRUE(rig.gate->wait_entered(4));  // frames 0, 1, 2 published, waiting in call 4
  auto c = rig.live->counts();
  EXPECT_EQ(c.captured, 3u);
  EXPECT_EQ(c.dropped, 2u);
  EXPECT_TRUE(c.held);
  Frame f;
  ASSERT_TRUE(rig.live->next(f).ok());
  EXPECT_EQ(index_of(f), 2);
  EXPECT_EQ(f.timestamp_s, 102.0);  // the inner source's stamp
  EXPECT_EQ(f.sequence, 0u);        // renumbered over the frames handed out
  EXPECT_FALSE(rig.live->frame_ready());
  rig.gate->release();
  ASSERT_TRUE(rig.gate->wait_entered(5));
  ASSERT_TRUE(rig.live->next(f).ok());
  EXPECT_EQ(index_of(f), 3);
  EXPECT_EQ(f.sequence, 1u);
  c = rig.live->counts();
  EXPECT_EQ(c.captured, 4u);
  EXPECT_EQ(c.handed_out, 2u);
  EXPECT_EQ(c.dropped, 2u);
  expect_consistent(c);
}

TEST(LiveFrameSource, AHandedOutImageIsNeverWrittenByTheThread) {
  // The inner source rewrites one buffer per frame; the frame handed out must keep its pixels.
  Rig rig;
  rig.gate->release();
  Frame first;
  ASSERT_TRUE(rig.next(first).ok());
  ASSERT_EQ(index_of(first), 0);
  rig.gate->release(3);
  ASSERT_TRUE(rig.gate->wait_entered(5));  // three more frames captured into the buffer
  EXPECT_EQ(index_of(first), 0);
  Frame f;
  ASSERT_TRUE(rig.live->next(f).ok());
  EXPECT_EQ(index_of(f), 3);
  EXPECT_EQ(index_of(first), 0);
  EXPECT_NE(f.image.data, first.image.data);
}

TEST(LiveFrameSource, TheLastFrameComesBeforeTheEndOfStreamUnderAnyScheduling) {
  for (int run = 0; run < 20; ++run) {
    FakeOptions o;
    o.frames = 5;
    auto live = LiveFrameSource::start(std::make_unique<IndexedSource>(o));
    ASSERT_TRUE(live);
    Status end;
    const auto got = drain(**live, &end);
    EXPECT_TRUE(end_of_stream(end)) << end.message();
    EXPECT_EQ(end.message(), "end of stream: fake camera");
    ASSERT_FALSE(got.empty());
    EXPECT_EQ(got.back(), 4) << "run " << run;
    const auto c = (*live)->counts();
    EXPECT_EQ(c.captured, 5u);
    EXPECT_EQ(c.handed_out, got.size());
    EXPECT_FALSE(c.held);
    expect_consistent(c);
    // The end sticks and is ready at once.
    Frame f;
    EXPECT_TRUE((*live)->frame_ready());
    EXPECT_TRUE(end_of_stream((*live)->next(f)));
  }
}

TEST(LiveFrameSource, AFrameHeldWhenTheStreamEndsIsHandedOutFirst) {
  FakeOptions o;
  o.frames = 5;
  Rig rig(o);
  rig.gate->release(5);
  ASSERT_TRUE(rig.gate->wait_entered(6));  // frame 4 held, the thread in the call that ends
  rig.gate->release();
  Frame f;
  ASSERT_TRUE(rig.next(f).ok());
  EXPECT_EQ(index_of(f), 4);
  EXPECT_TRUE(end_of_stream(rig.next(f)));
  const auto c = rig.live->counts();
  EXPECT_EQ(c.captured, 5u);
  EXPECT_EQ(c.handed_out, 1u);
  EXPECT_EQ(c.dropped, 4u);
}

TEST(LiveFrameSource, AnInnerErrorComesAfterTheFramesBeforeItAndSticks) {
  FakeOptions o;
  o.fail_at = 2;
  Rig rig(o);
  rig.gate->release();
  Frame f;
  ASSERT_TRUE(rig.next(f).ok());
  EXPECT_EQ(index_of(f), 0);
  rig.gate->release(2);  // frame 1, then the failing grab
  ASSERT_TRUE(rig.next(f).ok()) << "frame 1 was captured before the error";
  EXPECT_EQ(index_of(f), 1);
  const Status err = rig.next(f);
  EXPECT_EQ(err.code(), StatusCode::unavailable);
  EXPECT_EQ(err.message(), "fake camera: grab failed");  // named after the source
  EXPECT_TRUE(rig.live->frame_ready());
  for (int k = 0; k < 3; ++k) {
    const Status again = rig.live->next(f);
    EXPECT_EQ(again.code(), err.code());
    EXPECT_EQ(again.message(), err.message());
  }
  const auto c = rig.live->counts();
  EXPECT_EQ(c.captured, 2u);
  EXPECT_EQ(c.handed_out, 2u);
  EXPECT_EQ(c.dropped, 0u);
}

TEST(LiveFrameSource, AnExceptionInTheInnerSourceBecomesAnError) {
  FakeOptions o;
  o.throw_at = 1;
  Rig rig(o);
  rig.gate->open();
  Status end;
  const auto got = drain(*rig.live, &end);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(end.code(), StatusCode::internal);
  EXPECT_EQ(end.message(), "fake camera: exception: driver exploded");
}

TEST(LiveFrameSource, DestructionWhileTheInnerSourceBlocksTerminates) {
  auto gate = std::make_shared<Gate>();
  FakeOptions o;
  o.gate = gate;
  auto live = LiveFrameSource::start(std::make_unique<IndexedSource>(o));
  ASSERT_TRUE(live);
  ASSERT_TRUE(gate->wait_entered(1));
  // The destructor waits for the grab in progress; once it returns, the thread stops.
  auto done = std::async(std::launch::async, [&] { live->reset(); });
  gate->open();
  EXPECT_EQ(done.wait_for(kSafety), std::future_status::ready);
}

TEST(LiveFrameSource, DestructionWhileCapturingTerminates) {
  FakeOptions o;
  o.sleep = 500us;  // an endless camera
  auto live = LiveFrameSource::start(std::make_unique<IndexedSource>(o));
  ASSERT_TRUE(live);
  ASSERT_TRUE((*live)->wait_for_frame(kSafety));
  live->reset();  // returns: the test ends
}

TEST(LiveFrameSource, AnEndlessCameraReadSlowlyGivesRealFramesInOrder) {
  FakeOptions o;
  o.sleep = 300us;
  auto live = LiveFrameSource::start(std::make_unique<IndexedSource>(o));
  ASSERT_TRUE(live);
  std::vector<int> got;
  Frame f;
  for (int k = 0; k < 40; ++k) {
    ASSERT_TRUE((*live)->wait_for_frame(kSafety));
    ASSERT_TRUE((*live)->next(f).ok());
    const int i = index_of(f);
    ASSERT_GE(i, 0);
    if (!got.empty()) {
      EXPECT_GT(i, got.back());
    }
    EXPECT_EQ(f.sequence, got.size());
    got.push_back(i);
    if (k % 4 == 0) std::this_thread::sleep_for(1ms);  // a slow consumer: frames get dropped (not asserted)
    expect_consistent((*live)->counts());
  }
  const auto c = (*live)->counts();
  EXPECT_EQ(c.handed_out, 40u);
  EXPECT_GE(c.captured, static_cast<std::uint64_t>(got.back()) + 1);
  expect_consistent(c);
}

TEST(LiveFrameSource, WrapsAMemorySourceDeliveringItsLastFrameThenTheEnd) {
  std::vector<Frame> frames;
  for (int i = 0; i < 6; ++i) frames.push_back({cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(10 * i)), 1.0 + 0.1 * i, 0});
  auto live = LiveFrameSource::start(std::make_unique<MemoryFrameSource>(std::move(frames)));
  ASSERT_TRUE(live);
  EXPECT_EQ((*live)->describe(), "memory frames");
  Frame f, last;
  Status s;
  std::uint64_t n = 0;
  double previous = 0.0;
  while (true) {
    ASSERT_TRUE((*live)->wait_for_frame(kSafety));
    if (!(s = (*live)->next(f)).ok()) break;
    EXPECT_GT(f.timestamp_s, previous);
    previous = f.timestamp_s;
    const int i = static_cast<int>(std::lround((f.timestamp_s - 1.0) / 0.1));
    EXPECT_EQ(f.image.at<cv::Vec3b>(3, 3)[0], 10 * i);
    EXPECT_EQ(f.sequence, n++);
    last = f;
  }
  EXPECT_TRUE(end_of_stream(s));
  EXPECT_EQ(s.message(), "end of stream: memory frames");
  ASSERT_FALSE(last.image.empty());
  EXPECT_DOUBLE_EQ(last.timestamp_s, 1.5);
  EXPECT_EQ(last.image.at<cv::Vec3b>(0, 0)[0], 50);
  EXPECT_EQ((*live)->counts().captured, 6u);
  expect_consistent((*live)->counts());
}

}  // namespace
}  // namespace fsd::vision
