// SPDX-License-Identifier: MIT
// Live cameras in the car loop: CarCameras (fsd/car/cameras.hpp) over a
// vision::LiveFrameSource gives the same cone frames as over the source itself when the
// frames come at their capture times, and `fsd-car --run` with `type: device` cameras
// (opened behind a capture thread; refused beside a replayed bus, whose clock differs).
//
// The capture thread is paced by the test: the inner source hands out a frame only when
// the test releases it (at the tick of its capture time), and the test waits for
// frame_ready() before it polls, so the run is deterministic; waits have 5 s caps as
// safety nets only.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "source_dir.hpp"
#include "fsd/car/cameras.hpp"
#include "fsd/car/car_loop.hpp"
#include "fsd/perception/reference_cameras.hpp"
#include "fsd/vision/live_frame_source.hpp"
#include "fsd/vision/synthetic_camera.hpp"
#include "rendered_lane.hpp"

namespace fs = std::filesystem;
using namespace fsd;
using namespace std::chrono_literals;

namespace {

constexpr double kT0 = 10.0, kPeriod = 0.05;  // captures at 20 Hz on the loop's clock [s]
constexpr int kFrames = 5;

perception::PinholeCamera camera() { return perception::paper_near_camera(0.3, 0.5); }  // 960x600

/// The lane drive of rendered_lane.hpp, seen by camera().
std::vector<vision::Frame> render_frames() {
  fsd::testing::LaneDrive d;
  d.frames = kFrames;
  d.t0_s = kT0;
  d.period_s = kPeriod;
  return fsd::testing::render_lane_drive(camera(), d);
}

/// A camera whose next() hands out its next frame (then the end) only when released.
class PacedSource final : public vision::FrameSource {
 public:
  explicit PacedSource(std::vector<vision::Frame> frames) : frames_(std::move(frames)) {}
  void release(int n = 1) {
    {
      std::lock_guard<std::mutex> l(m_);
      permits_ += n;
    }
    cv_.notify_all();
  }
  Status next(vision::Frame& frame) override {
    {
      std::unique_lock<std::mutex> l(m_);
      cv_.wait(l, [&] { return permits_ > 0; });
      --permits_;
    }
    if (index_ >= frames_.size()) return vision::end_of_stream_status(describe());
    frame = frames_[index_++];
    return Status::ok_status();
  }
  std::string describe() const override { return "paced camera"; }

 private:
  std::vector<vision::Frame> frames_;
  std::size_t index_ = 0;
  std::mutex m_;
  std::condition_variable cv_;
  int permits_ = 0;
};

car::CarPerceptionOptions fixed_latency() {
  car::CarPerceptionOptions o;
  o.processing_latency_s = 0.035;  // arrival = capture + 35 ms: the ticks do not depend on the machine
  return o;
}

std::int64_t tick_ns(int k) { return 9'990'000'000 + 10'000'000LL * k; }  // 10 ms ticks from 9.99 s
constexpr int kTicks = 40;                                                  // to 10.38 s

}  // namespace

TEST(CarCamerasLive, ALiveSourcePacedAtCaptureTimeGivesTheSameConeFrames) {
  const auto frames = render_frames();
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));

  // The source itself: CarCameras reads ahead and processes each frame at its tick.
  std::vector<car::CarCamera> direct;
  direct.push_back({"front", std::make_unique<vision::MemoryFrameSource>(frames), camera()});
  auto ref_cams = car::CarCameras::create(std::move(direct), fixed_latency());
  ASSERT_TRUE(ref_cams) << ref_cams.error().message();
  std::vector<car::ConeFrameRecord> ref;
  for (int k = 0; k < kTicks; ++k) ASSERT_TRUE(ref_cams->poll(tick_ns(k), ref).ok());
  EXPECT_TRUE(ref_cams->done());

  // The same frames behind a capture thread, each released at the first tick at or after
  // its capture (as a camera delivers it) and waited for before the poll.
  auto paced = std::make_unique<PacedSource>(frames);
  PacedSource* camera_side = paced.get();
  auto live = vision::LiveFrameSource::start(std::move(paced));
  ASSERT_TRUE(live) << live.error().message();
  const vision::LiveFrameSource* live_view = live->get();
  std::vector<car::CarCamera> cams;
  cams.push_back({"front", std::move(*live), camera()});
  auto live_cams = car::CarCameras::create(std::move(cams), fixed_latency());
  ASSERT_TRUE(live_cams) << live_cams.error().message();
  // The capture thread must be able to finish before the source is destroyed, whatever fails below.
  struct ReleaseOnExit {
    PacedSource* s;
    ~ReleaseOnExit() { s->release(1000); }
  } release_on_exit{camera_side};

  std::vector<car::ConeFrameRecord> got;
  int released = 0;
  for (int k = 0; k < kTicks; ++k) {
    const std::int64_t t = tick_ns(k);
    // Nothing before the first capture: the loop polls a source without a frame and does not block.
    if (released == 0) {
      EXPECT_FALSE(live_view->frame_ready());
    }
    if (released <= kFrames && (released == kFrames || frames[released].timestamp_s * 1e9 <= static_cast<double>(t))) {
      camera_side->release();  // the next frame, or after the last one the end of the stream
      ++released;
      ASSERT_TRUE(live_view->wait_for_frame(5s)) << "tick " << k;
    }
    ASSERT_TRUE(live_cams->poll(t, got).ok());
  }
  EXPECT_TRUE(live_cams->done());
  const auto n = live_view->counts();
  EXPECT_EQ(n.captured, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(n.handed_out, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(n.dropped, 0u);

  ASSERT_EQ(got.size(), ref.size());
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames));
  std::size_t cones = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].capture_s, ref[i].capture_s) << i;
    EXPECT_EQ(got[i].arrival_ns, ref[i].arrival_ns) << i;
    ASSERT_EQ(got[i].cones.size(), ref[i].cones.size()) << i;
    cones += got[i].cones.size();
    for (std::size_t j = 0; j < got[i].cones.size(); ++j) {
      EXPECT_EQ(got[i].cones[j].color, ref[i].cones[j].color);
      EXPECT_EQ(got[i].cones[j].position_m, ref[i].cones[j].position_m) << i << " " << j;
    }
  }
  EXPECT_GT(cones, 3u * kFrames) << "the comparison needs cones in the frames";
}

#ifdef FSD_CAR_EXE
namespace {

struct RunResult {
  int exit_code = -1;
  std::string output;
};

RunResult run_car(const fs::path& dir, const std::string& yaml) {
  fs::create_directories(dir);
  std::ofstream(dir / "car.yaml") << yaml;
  const fs::path out = dir / "stdout.txt";
  const std::string cmd = std::string(FSD_CAR_EXE) + " --run " + (dir / "car.yaml").string() + " --out " +
                          (dir / "out").string() + " > " + out.string() + " 2>&1";
  RunResult r;
  r.exit_code = WEXITSTATUS(std::system(cmd.c_str()));
  auto text = car::read_text_file(out);
  if (text) r.output = *text;
  return r;
}

}  // namespace

TEST(FsdCarRunLive, AMissingDeviceIsTheDevicesErrorNotARefusal) {
  // A live bus (can.interface) and a device camera: the camera is opened (behind its
  // capture thread) before the bus, so its own error is what a missing camera gives.
  const fs::path dir = fs::path(FSD_CAR_CAMERA_WORK) / "live_missing";
  fs::remove_all(dir);
  const auto r = run_car(dir, std::string("can:\n  interface: can0\n  dbc: ") + fsd::testing::source_dir() +
                                  "/data/can/fsd.dbc\ncameras:\n"
                                  "  - {name: front, source: {type: device, path: /dev/fsd-test-no-such-camera}}\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cameras[0] 'front': camera device /dev/fsd-test-no-such-camera: no such device"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("not supported"), std::string::npos) << r.output;
}

TEST(FsdCarRunLive, ADeviceCameraBesideAReplayedBusIsRefusedForItsClock) {
  // can.log ticks the loop on the log's time, a device stamps the host's steady clock:
  // refused, naming the camera and why, before the device is opened (the path is missing:
  // opening it first would give its 'no such device').
  const fs::path dir = fs::path(FSD_CAR_CAMERA_WORK) / "live_replay";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "can.log") << "(10.000000) can0 0A2#0000000000000000\n";
  const auto r = run_car(dir, std::string("can:\n  log: can.log\n  dbc: ") + fsd::testing::source_dir() +
                                  "/data/can/fsd.dbc\ncameras:\n"
                                  "  - {name: left, source: {type: images, path: missing_dir}}\n"
                                  "  - {name: front, source: {type: device, path: /dev/fsd-test-no-such-camera}}\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cameras[1] 'front': a device camera stamps its frames with the host's steady clock, but "
                          "can.log replays the bus on the log's time"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("no such device"), std::string::npos) << r.output;
}
#endif
