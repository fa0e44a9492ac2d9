// SPDX-License-Identifier: MIT
// The car's camera perception on its own thread (fsd/car/perception_worker.hpp):
// PerceptionWorker over closed vision::MemoryFrameSources of rendered frames, with a fixed
// processing latency and a clock the test sets, gives the cone frames a single-threaded
// CarCameras gives over the same frames, bit for bit and at the same ticks; errors stick
// and name the camera; the destructor stops a worker whose sources are still open.
//
// Deterministic: the test sets the worker's clock and then waits until the worker has
// finished a poll at that time (the injected clock counts its calls: the call after the
// one that read the new time starts only after that poll's cone frames were queued).
// No result depends on timing; waits have 5 s caps as safety nets only.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "fsd/car/cameras.hpp"
#include "fsd/car/car_loop.hpp"
#include "fsd/perception/reference_cameras.hpp"
#include "fsd/vision/synthetic_camera.hpp"
#include "fsd/car/perception_worker.hpp"
#include "rendered_lane.hpp"

using namespace fsd;
using namespace std::chrono_literals;

namespace {

constexpr double kT0 = 10.0, kPeriod = 0.05;  // captures at 20 Hz on the loop's clock [s]
constexpr int kFrames = 5;
constexpr double kLatency = 0.035;  // arrival = capture + 35 ms
constexpr std::int64_t kFirstArrivalNs = 10'035'000'000;

const char* const kNames[2] = {"left", "right"};
perception::PinholeCamera camera(int k) { return perception::paper_near_camera(k == 0 ? 0.48 : -0.48, 0.5); }  // 960x600

/// The lane drive of rendered_lane.hpp (rows 3..13 m, 2.5 m apart) seen by camera k
/// (both cameras capture together, as hardware-triggered cameras do).
std::vector<vision::Frame> render_frames(int k) {
  fsd::testing::LaneDrive d;
  d.frames = kFrames;
  d.t0_s = kT0;
  d.period_s = kPeriod;
  d.first_x_m = 3.0;
  d.last_x_m = 13.0;
  d.spacing_m = 2.5;
  d.seed = 11u + static_cast<std::uint32_t>(k);
  return fsd::testing::render_lane_drive(camera(k), d);
}

/// Closed memory sources of the frames (each with its own copy of the images).
car::CarCameras make_cameras(const std::vector<vision::Frame> (&frames)[2]) {
  std::vector<car::CarCamera> cams;
  for (int k = 0; k < 2; ++k) {
    std::vector<vision::Frame> copy;
    for (const auto& f : frames[k]) copy.push_back({f.image.clone(), f.timestamp_s, f.sequence});
    cams.push_back({kNames[k], std::make_unique<vision::MemoryFrameSource>(std::move(copy)), camera(k)});
  }
  car::CarPerceptionOptions o;
  o.processing_latency_s = kLatency;  // the ticks do not depend on the machine
  auto c = car::CarCameras::create(std::move(cams), o);
  EXPECT_TRUE(c) << c.error().message();
  return std::move(*c);
}

/// The worker's clock, set by the test; counts its calls.
struct TestClock {
  std::atomic<std::int64_t> now{0};
  std::atomic<long> calls{0};
  std::function<std::int64_t()> function() {
    return [this] {
      calls.fetch_add(1);
      return now.load();
    };
  }
};

std::unique_ptr<car::PerceptionWorker> start(car::CarCameras cameras, TestClock& clock,
                                             std::size_t queue_capacity = car::PerceptionWorkerOptions{}.queue_capacity) {
  car::PerceptionWorkerOptions o;
  o.clock = clock.function();
  o.queue_capacity = queue_capacity;
  auto w = car::PerceptionWorker::start(std::move(cameras), o);
  EXPECT_TRUE(w) << w.error().message();
  return w ? std::move(*w) : nullptr;
}

/// Sets the clock to t_ns and returns once the worker has finished a poll at t_ns (or has
/// stopped). The clock call that brings `calls` to c0 + 1 reads the time after the store
/// (it comes after the load of c0); the call that brings it to c0 + 2 comes after that
/// poll's results were queued.
void advance_to(TestClock& clock, const car::PerceptionWorker& w, std::int64_t t_ns) {
  clock.now.store(t_ns);
  const long c0 = clock.calls.load();
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (clock.calls.load() < c0 + 2 && !w.stopped()) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "the worker did not poll at " << t_ns;
    std::this_thread::sleep_for(100us);
  }
}

template <typename Pred>
bool wait_until(Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(100us);
  }
  return true;
}

std::int64_t tick_ns(int k) { return 9'990'000'000 + 10'000'000LL * k; }  // 10 ms ticks from 9.99 s
constexpr int kTicks = 40;                                                  // to 10.38 s

void expect_same(const car::ConeFrameRecord& a, const car::ConeFrameRecord& b, const std::string& where) {
  EXPECT_EQ(a.capture_s, b.capture_s) << where;
  EXPECT_EQ(a.arrival_ns, b.arrival_ns) << where;
  ASSERT_EQ(a.cones.size(), b.cones.size()) << where;
  for (std::size_t j = 0; j < a.cones.size(); ++j) {
    EXPECT_EQ(a.cones[j].color, b.cones[j].color) << where << " cone " << j;
    EXPECT_EQ(a.cones[j].position_m, b.cones[j].position_m) << where << " cone " << j;
    EXPECT_EQ(a.cones[j].covariance_m2, b.cones[j].covariance_m2) << where << " cone " << j;
  }
}

class PerceptionWorkerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (int k = 0; k < 2; ++k) frames_[k] = render_frames(k);
  }
  static std::vector<vision::Frame> frames_[2];
};
std::vector<vision::Frame> PerceptionWorkerTest::frames_[2];

}  // namespace

TEST_F(PerceptionWorkerTest, GivesTheSingleThreadedConeFramesAtTheSameTicks) {
  // The reference: CarCameras polled on the loop's thread at every tick.
  car::CarCameras ref_cams = make_cameras(frames_);
  std::vector<std::vector<car::ConeFrameRecord>> ref(kTicks);
  for (int k = 0; k < kTicks; ++k) ASSERT_TRUE(ref_cams.poll(tick_ns(k), ref[k]).ok());
  EXPECT_TRUE(ref_cams.done());

  TestClock clock;
  clock.now = tick_ns(0) - 1'000'000'000;  // before any capture
  auto w = start(make_cameras(frames_), clock);
  ASSERT_TRUE(w);
  EXPECT_EQ(w->size(), 2u);
  std::size_t cones = 0, got_frames = 0;
  for (int k = 0; k < kTicks; ++k) {
    advance_to(clock, *w, tick_ns(k));
    std::vector<car::ConeFrameRecord> got;
    ASSERT_TRUE(w->take(got).ok()) << "tick " << k;
    ASSERT_EQ(got.size(), ref[k].size()) << "tick " << k;
    for (std::size_t i = 0; i < got.size(); ++i) {
      expect_same(got[i], ref[k][i], "tick " + std::to_string(k));
      cones += got[i].cones.size();
    }
    got_frames += got.size();
  }
  EXPECT_EQ(got_frames, static_cast<std::size_t>(kFrames));
  EXPECT_GT(cones, 3u * kFrames) << "the comparison needs cones in the frames";
  EXPECT_TRUE(wait_until([&] { return w->stopped(); }));
  EXPECT_TRUE(w->done());
  const auto n = w->counts();
  EXPECT_EQ(n.cone_frames, kFrames);
  EXPECT_EQ(n.cameras.frames, 2L * kFrames);
  EXPECT_EQ(n.cameras.cone_frames, kFrames);
  EXPECT_EQ(n.cameras.cones, ref_cams.counts().cones);
  EXPECT_EQ(n.max_queue, 1u);  // one cone frame per tick at most: 20 Hz captures, 100 Hz ticks
  EXPECT_GE(n.polls, static_cast<long>(kTicks));
  EXPECT_GE(n.max_poll_ms, 0.0);
}

TEST_F(PerceptionWorkerTest, TakeGivesNothingBeforeTheArrivalTime) {
  TestClock clock;
  clock.now = kFirstArrivalNs - 1;  // every frame captured by then is processed, none has arrived
  auto w = start(make_cameras(frames_), clock);
  ASSERT_TRUE(w);
  advance_to(clock, *w, kFirstArrivalNs - 1);
  std::vector<car::ConeFrameRecord> got;
  ASSERT_TRUE(w->take(got).ok());
  EXPECT_TRUE(got.empty());
  EXPECT_FALSE(w->done());
  EXPECT_EQ(w->counts().cameras.cone_frames, 1) << "the first capture is processed, waiting for its arrival";

  advance_to(clock, *w, kFirstArrivalNs);
  ASSERT_TRUE(w->take(got).ok());
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].arrival_ns, kFirstArrivalNs);
  EXPECT_EQ(got[0].capture_s, kT0);

  // The rest at once, the queue holding them all; a late tick takes only what had arrived
  // by its time (up_to_ns), the next the others, in arrival order.
  advance_to(clock, *w, 20'000'000'000);
  EXPECT_EQ(w->counts().max_queue, static_cast<std::size_t>(kFrames - 1));
  got.clear();
  ASSERT_TRUE(w->take(got, kFirstArrivalNs + 100'000'000).ok());
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].arrival_ns, kFirstArrivalNs + 100'000'000);
  ASSERT_TRUE(w->take(got).ok());
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames - 1));
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_LT(got[i - 1].arrival_ns, got[i].arrival_ns);
  EXPECT_TRUE(w->done());
}

TEST_F(PerceptionWorkerTest, DoneAfterEverySourceEndedAndEveryConeFrameWasTaken) {
  TestClock clock;
  clock.now = 20'000'000'000;  // after every arrival
  auto w = start(make_cameras(frames_), clock);
  ASSERT_TRUE(w);
  ASSERT_TRUE(wait_until([&] { return w->stopped(); })) << "the worker stops at the end of its sources";
  EXPECT_FALSE(w->done()) << "cone frames wait to be taken";
  std::vector<car::ConeFrameRecord> got;
  ASSERT_TRUE(w->take(got).ok());
  EXPECT_EQ(got.size(), static_cast<std::size_t>(kFrames));
  EXPECT_TRUE(w->done());
  ASSERT_TRUE(w->take(got).ok());  // nothing more, still ok
  EXPECT_EQ(got.size(), static_cast<std::size_t>(kFrames));
}

TEST_F(PerceptionWorkerTest, AnImageOfTheWrongSizeIsAStickyErrorNamingTheCamera) {
  std::vector<vision::Frame> frames[2];
  for (int k = 0; k < 2; ++k) frames[k] = frames_[k];
  cv::Mat small;
  cv::resize(frames[1][2].image, small, cv::Size(480, 300));
  frames[1][2].image = small;  // the right camera's third frame: 480x300, its intrinsics say 960x600
  TestClock clock;
  auto w = start(make_cameras(frames), clock);
  ASSERT_TRUE(w);
  // The two cone frames before it arrive at their ticks.
  advance_to(clock, *w, kFirstArrivalNs + 50'000'000);
  std::vector<car::ConeFrameRecord> got;
  ASSERT_TRUE(w->take(got).ok());
  EXPECT_EQ(got.size(), 2u);
  EXPECT_FALSE(w->stopped());

  advance_to(clock, *w, kFirstArrivalNs + 100'000'000);  // the third capture is processed
  ASSERT_TRUE(wait_until([&] { return w->stopped(); })) << "an error stops the worker";
  for (int i = 0; i < 2; ++i) {  // sticky
    const Status s = w->take(got);
    ASSERT_FALSE(s.ok()) << "take " << i;
    EXPECT_EQ(s.code(), StatusCode::invalid_argument);
    EXPECT_NE(s.message().find("camera 'right'"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("frame 2 is 480x300 px"), std::string::npos) << s.message();
  }
  EXPECT_EQ(got.size(), 2u);
  EXPECT_FALSE(w->done());
  const long polls = w->counts().polls;
  clock.now = 30'000'000'000;
  std::this_thread::sleep_for(5ms);  // a stopped worker no longer polls (no pass/fail on timing: it must not poll at all)
  EXPECT_EQ(w->counts().polls, polls);
}

TEST_F(PerceptionWorkerTest, TheDestructorStopsAWorkerWhoseSourcesAreOpen) {
  // A source fed while it runs, with nothing pushed: the worker idles until it is destroyed.
  std::vector<car::CarCamera> cams;
  cams.push_back({"front", std::make_unique<vision::MemoryFrameSource>(), camera(0)});
  auto c = car::CarCameras::create(std::move(cams), {});
  ASSERT_TRUE(c) << c.error().message();
  TestClock clock;
  clock.now = 20'000'000'000;
  auto w = start(std::move(*c), clock);
  ASSERT_TRUE(w);
  ASSERT_TRUE(wait_until([&] { return clock.calls.load() >= 3; })) << "the worker polls while idle";
  std::vector<car::ConeFrameRecord> got;
  EXPECT_TRUE(w->take(got).ok());
  EXPECT_TRUE(got.empty());
  EXPECT_FALSE(w->done());
  EXPECT_FALSE(w->stopped());
  w.reset();  // returns: the idle wait is woken by the stop request
  SUCCEED();
}

TEST_F(PerceptionWorkerTest, TheDefaultClockIsTheSteadyClock) {
  // Frames stamped on the steady clock (as a device camera stamps them), measured latency.
  const double now_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  std::vector<car::CarCamera> cams;
  std::vector<vision::Frame> copy;
  for (int i = 0; i < 2; ++i)
    copy.push_back({frames_[0][static_cast<std::size_t>(i)].image.clone(), now_s - 1.0 + 0.05 * i, 0});
  cams.push_back({"front", std::make_unique<vision::MemoryFrameSource>(std::move(copy)), camera(0)});
  auto c = car::CarCameras::create(std::move(cams), {});
  ASSERT_TRUE(c) << c.error().message();
  auto w = car::PerceptionWorker::start(std::move(*c));
  ASSERT_TRUE(w) << w.error().message();
  std::vector<car::ConeFrameRecord> got;
  ASSERT_TRUE(wait_until([&] { return (*w)->take(got).ok() && got.size() == 2u; }));
  EXPECT_TRUE((*w)->done());
  EXPECT_GT(got[0].arrival_ns, static_cast<std::int64_t>((now_s - 1.0) * 1e9)) << "capture + the measured time";
}

TEST_F(PerceptionWorkerTest, AFullQueueDropsTheOldestConeFramesAndCountsThem) {
  // A loop that takes nothing while all five cone frames arrive: with room for two, the
  // three oldest are dropped and counted, and the next take gets the two newest.
  TestClock clock;
  clock.now = 20'000'000'000;  // after every arrival
  auto w = start(make_cameras(frames_), clock, 2);
  ASSERT_TRUE(w);
  ASSERT_TRUE(wait_until([&] { return w->stopped(); })) << "the worker stops at the end of its sources";
  const car::PerceptionWorkerCounts n = w->counts();
  EXPECT_EQ(n.cone_frames, kFrames);
  EXPECT_EQ(n.dropped, kFrames - 2);
  EXPECT_EQ(n.max_queue, 2u);
  std::vector<car::ConeFrameRecord> got;
  ASSERT_TRUE(w->take(got).ok());
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].capture_s, kT0 + (kFrames - 2) * kPeriod);
  EXPECT_EQ(got[1].capture_s, kT0 + (kFrames - 1) * kPeriod);
  EXPECT_TRUE(w->done());
}

/// Starts a worker on one camera with no frames: for options the worker must refuse.
Expected<std::unique_ptr<car::PerceptionWorker>> start_on_an_empty_rig(const car::PerceptionWorkerOptions& o) {
  std::vector<car::CarCamera> cams;
  cams.push_back({"front", std::make_unique<vision::MemoryFrameSource>(std::vector<vision::Frame>{}), camera(0)});
  auto c = car::CarCameras::create(std::move(cams), {});
  if (!c) return c.error();
  return car::PerceptionWorker::start(std::move(*c), o);
}

TEST(PerceptionWorker, RefusesAZeroQueueCapacity) {
  car::PerceptionWorkerOptions o;
  o.queue_capacity = 0;
  auto w = start_on_an_empty_rig(o);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(w.error().message().find("queue_capacity"), std::string::npos) << w.error().message();
}

TEST(PerceptionWorker, RefusesANonPositiveIdleWait) {
  car::PerceptionWorkerOptions o;
  o.idle_wait = 0us;
  auto w = start_on_an_empty_rig(o);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code(), StatusCode::invalid_argument);
  EXPECT_NE(w.error().message().find("idle_wait"), std::string::npos) << w.error().message();
}
