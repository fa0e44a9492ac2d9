// SPDX-License-Identifier: MIT
// The car's cameras in its loop (fsd/car/cameras.hpp) and `fsd-car --run` with
// image-directory cameras: a known cone layout is rendered by fsd::vision's synthetic
// camera for a car driving along it, written as image directories (the `images` frame
// source), and the cone frames are checked against the true cones in the vehicle frame
// at each frame's capture time.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "source_dir.hpp"
#include "fsd/car/cameras.hpp"
#include "fsd/car/car_loop.hpp"
#include "fsd/perception/reference_cameras.hpp"
#include "fsd/vision/synthetic_camera.hpp"

namespace fs = std::filesystem;
using namespace fsd;

namespace {

constexpr double kCameraYaw = 0.48;     // the example cameras of config/fsd-car.yaml, at half size
constexpr double kScale = 0.5;    // 960x600
constexpr double kT0 = 10.0;      // first capture on the loop's clock [s]
constexpr double kPeriod = 0.05;  // 20 Hz
constexpr int kFrames = 6;
constexpr double kSpeed = 3.0;    // the car drives along +x [m/s]

struct WorldCone {
  ConeColor colour;
  double x, y;
};

/// A straight lane 3.2 m wide with a big orange cone: a layout with every colour class
/// the colour detector tells apart at ranges 3..13 m.
std::vector<WorldCone> layout() {
  std::vector<WorldCone> w;
  for (double x = 4.0; x <= 14.0; x += 2.5) {
    w.push_back({ConeColor::blue, x, 1.6});
    w.push_back({ConeColor::yellow, x, -1.6});
  }
  w.push_back({ConeColor::orange_big, 7.5, 2.6});
  return w;
}

double car_x(int frame) { return kSpeed * kPeriod * frame; }

/// The true cones in the vehicle frame at frame i (the car at (car_x, 0), heading +x).
std::vector<vision::SceneCone> truth(int frame) {
  std::vector<vision::SceneCone> s;
  for (const auto& c : layout()) s.push_back({c.colour, Eigen::Vector3d(c.x - car_x(frame), c.y, 0.0)});
  return s;
}

perception::PinholeCamera camera(int k) { return perception::paper_near_camera(k == 0 ? kCameraYaw : -kCameraYaw, kScale); }

/// Renders the drive into dir/left and dir/right (timestamps.csv: equal stamps, as
/// hardware-triggered cameras give).
void render_drive(const fs::path& dir) {
  fs::remove_all(dir);
  for (int k = 0; k < 2; ++k) {
    vision::SyntheticCameraOptions so;
    so.render_depth = false;  // the car's sources have no depth
    so.seed = 7u + static_cast<std::uint32_t>(k);
    vision::SyntheticCamera cam = vision::SyntheticCamera::create(camera(k), so).value();
    auto w = vision::ImageDirectoryWriter::create(dir / (k == 0 ? "left" : "right"));
    ASSERT_TRUE(w) << w.error().message();
    vision::SyntheticFrame f;
    for (int i = 0; i < kFrames; ++i) {
      const auto scene = truth(i);
      ASSERT_TRUE(cam.render(scene, f).ok());
      ASSERT_TRUE(w->write(f.image, kT0 + kPeriod * i).ok());
    }
  }
}

std::vector<car::CarCamera> open_drive(const fs::path& dir) {
  std::vector<car::CarCamera> cams;
  for (int k = 0; k < 2; ++k) {
    auto src = vision::ImageDirectorySource::open(dir / (k == 0 ? "left" : "right"));
    EXPECT_TRUE(src) << src.error().message();
    if (!src) return {};
    cams.push_back({k == 0 ? "left" : "right", std::move(*src), camera(k)});
  }
  return cams;
}

/// How well a run's cone frames match the truth.
struct Match {
  int frames = 0, reported = 0, matched = 0, colour_errors = 0, in_view = 0, found = 0;
  double max_error_m = 0.0, max_rel_error = 0.0;
};

bool in_view(const perception::PinholeCamera& c, const Eigen::Vector3d& base) {
  const Eigen::Vector3d mid = base + Eigen::Vector3d(0, 0, 0.15);
  if (!(c.to_camera(mid).z() > 0.5)) return false;
  const Eigen::Vector2d px = c.project(mid);
  const auto& K = c.intrinsics;
  return px.x() > 10 && px.x() < K.width - 10 && px.y() > 10 && px.y() < K.height - 10;
}

/// A reported cone matches the nearest true cone within 0.15 m + 6 % of its range (mono
/// fits: range from the cone's image size). `found` counts true cones in view of a camera
/// within 12 m that some reported cone matched.
Match match(const std::vector<car::ConeFrameRecord>& frames) {
  Match m;
  for (const auto& f : frames) {
    const int i = static_cast<int>(std::lround((f.capture_s - kT0) / kPeriod));
    EXPECT_NEAR(f.capture_s, kT0 + kPeriod * i, 1e-9);
    EXPECT_GE(f.arrival_ns, static_cast<std::int64_t>(std::llround(f.capture_s * 1e6)) * 1000);
    const auto t = truth(i);
    std::vector<char> hit(t.size(), 0);
    ++m.frames;
    for (const auto& c : f.cones) {
      ++m.reported;
      std::size_t best = t.size();
      double best_d = INFINITY;
      for (std::size_t j = 0; j < t.size(); ++j) {
        const double d = (t[j].base.head<2>() - c.position_m).norm();
        if (d < best_d) best_d = d, best = j;
      }
      const double range = t[best].base.head<2>().norm();
      if (best_d > 0.15 + 0.06 * range) continue;
      ++m.matched;
      hit[best] = 1;
      m.max_error_m = std::max(m.max_error_m, best_d);
      m.max_rel_error = std::max(m.max_rel_error, best_d / range);
      if (c.color != t[best].colour) ++m.colour_errors;
      EXPECT_GT(c.covariance_m2.determinant(), 0.0);
    }
    for (std::size_t j = 0; j < t.size(); ++j) {
      if (t[j].base.head<2>().norm() > 12.0 || !(in_view(camera(0), t[j].base) || in_view(camera(1), t[j].base))) continue;
      ++m.in_view;
      m.found += hit[j];
    }
  }
  return m;
}

std::vector<car::ConeFrameRecord> run_cameras(car::CarCameras& cams, double until_s) {
  std::vector<car::ConeFrameRecord> out;
  // Ticks of 10 ms, as the car loop's: each gets the cone frames arrived by then.
  for (std::int64_t t = 9'990'000'000; t <= static_cast<std::int64_t>(until_s * 1e9); t += 10'000'000) {
    const Status s = cams.poll(t, out);
    EXPECT_TRUE(s.ok()) << s.message();
    if (!s.ok()) break;
  }
  return out;
}

void expect_good(const Match& m, int frames) {
  EXPECT_EQ(m.frames, frames);
  EXPECT_EQ(m.colour_errors, 0);
  EXPECT_EQ(m.matched, m.reported) << "false or badly placed cones";
  EXPECT_GE(m.found, static_cast<int>(0.9 * m.in_view)) << m.found << " of " << m.in_view;
  EXPECT_GT(m.in_view, 8 * frames);
}

}  // namespace

TEST(CarCameras, ImageDirectoriesGiveTheTrueConesInTheVehicleFrame) {
  const fs::path dir = fs::path(FSD_CAR_CAMERA_WORK) / "lib";
  render_drive(dir);
  auto cams = car::CarCameras::create(open_drive(dir), {});
  ASSERT_TRUE(cams) << cams.error().message();
  const auto frames = run_cameras(*cams, 11.0);
  EXPECT_TRUE(cams->done());
  const Match m = match(frames);
  std::printf("%d frames: %d cones reported, %d matched (max error %.3f m, %.1f %% of range), %d of %d in view found\n",
              m.frames, m.reported, m.matched, m.max_error_m, 100.0 * m.max_rel_error, m.found, m.in_view);
  expect_good(m, kFrames);
  EXPECT_EQ(cams->counts().frames, 2 * kFrames);
  EXPECT_EQ(cams->counts().cone_frames, kFrames);
}

TEST(CarCameras, OverlapIsMergedOnceAndFramesWaitForTheirCaptureTime) {
  const fs::path dir = fs::path(FSD_CAR_CAMERA_WORK) / "overlap";
  render_drive(dir);
  // Nothing is captured before 10 s: no frames yet, sources untouched beyond one look-ahead.
  auto cams = car::CarCameras::create(open_drive(dir), {});
  ASSERT_TRUE(cams);
  std::vector<car::ConeFrameRecord> out;
  ASSERT_TRUE(cams->poll(9'990'000'000, out).ok());
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(cams->counts().frames, 0);
  // The cameras overlap where |bearing| < 0.48 - atan(480 / 685.5) = 0.13 rad: of the
  // layout only the far pair (x 14 - car_x, |y| 1.6: 0.115..0.122 rad) is there, seen by
  // both cameras. It is reported once per frame after the merge, and twice without it
  // (dedup gate ~0: nothing merges).
  auto count_ahead = [](const std::vector<car::ConeFrameRecord>& fs) {
    int n = 0;
    for (const auto& f : fs)
      for (const auto& c : f.cones) n += std::abs(std::atan2(c.position_m.y(), c.position_m.x())) < 0.13;
    return n;
  };
  const auto merged = run_cameras(*cams, 11.0);
  car::CarPerceptionOptions no_merge;
  no_merge.dedup.gate_chi2 = 1e-9;
  auto cams2 = car::CarCameras::create(open_drive(dir), no_merge);
  ASSERT_TRUE(cams2);
  const auto unmerged = run_cameras(*cams2, 11.0);
  ASSERT_EQ(merged.size(), unmerged.size());
  const int a = count_ahead(merged), b = count_ahead(unmerged);
  std::printf("cones in the overlap (|bearing| < 0.13 rad): %d merged, %d unmerged\n", a, b);
  EXPECT_EQ(a, 2 * kFrames);
  EXPECT_EQ(b, 2 * a);
  const auto& n = cams->counts();
  EXPECT_EQ(n.detections - n.failed_fits - n.cones, 2 * kFrames);  // one merge per overlap cone
}

TEST(CarCameras, AFixedProcessingLatencyMakesArrivalsRepeatable) {
  // Measured processing times vary run to run; with processing_latency_s a replay hands
  // the stack each cone frame at capture + latency exactly, so its ticks repeat.
  const fs::path dir = fs::path(FSD_CAR_CAMERA_WORK) / "latency";
  render_drive(dir);
  car::CarPerceptionOptions o;
  o.processing_latency_s = 0.035;
  auto cams = car::CarCameras::create(open_drive(dir), o);
  ASSERT_TRUE(cams) << cams.error().message();
  const auto frames = run_cameras(*cams, 11.0);
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(frames[i].arrival_ns), (frames[i].capture_s + 0.035) * 1e9, 1000.0) << i;
    if (i > 0) {
      EXPECT_LT(frames[i - 1].capture_s, frames[i].capture_s);
    }
  }
  o.processing_latency_s = std::nan("");
  EXPECT_FALSE(car::CarCameras::create(open_drive(dir), o));
}

std::vector<vision::Frame> read_all(const fs::path& dir) {
  std::vector<vision::Frame> out;
  auto src = vision::ImageDirectorySource::open(dir);
  EXPECT_TRUE(src) << src.error().message();
  if (!src) return out;
  vision::Frame f;
  while ((*src)->next(f).ok()) out.push_back(f);
  return out;
}

TEST(CarCameras, PushedFramesWaitForTheOtherCameraOnlyWithinTheSyncWindow) {
  // Sources fed while the loop runs (the simulator's renders, a live camera) are read only
  // once frame_ready(); a group waits for a camera without a frame until the sync window
  // of its earliest frame (5 ms) has passed, then goes without it.
  const fs::path dir = fs::path(FSD_CAR_CAMERA_WORK) / "pushed";
  render_drive(dir);
  const auto left = read_all(dir / "left"), right = read_all(dir / "right");
  ASSERT_EQ(left.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(right.size(), static_cast<std::size_t>(kFrames));
  std::vector<car::CarCamera> cams;
  vision::MemoryFrameSource* src[2];
  for (int k = 0; k < 2; ++k) {
    auto m = std::make_unique<vision::MemoryFrameSource>();
    src[k] = m.get();
    cams.push_back({k == 0 ? "left" : "right", std::move(m), camera(k)});
  }
  car::CarPerceptionOptions o;
  o.processing_latency_s = 0.03;
  auto pushed = car::CarCameras::create(std::move(cams), o);
  ASSERT_TRUE(pushed) << pushed.error().message();
  auto ms = [](double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e3)) * 1'000'000; };
  std::vector<car::ConeFrameRecord> out;
  ASSERT_TRUE(src[0]->push(left[0]).ok());
  ASSERT_TRUE(pushed->poll(ms(10.004), out).ok());
  EXPECT_EQ(pushed->counts().frames, 0) << "the group must wait for the right camera inside the sync window";
  ASSERT_TRUE(src[1]->push(right[0]).ok());
  ASSERT_TRUE(pushed->poll(ms(10.004), out).ok());
  EXPECT_EQ(pushed->counts().frames, 2);
  EXPECT_EQ(pushed->counts().cone_frames, 1);
  EXPECT_TRUE(out.empty()) << "arrives at capture + 30 ms";
  ASSERT_TRUE(pushed->poll(ms(10.030), out).ok());
  ASSERT_EQ(out.size(), 1u);
  // The same cones as the image directories give for that capture (same pixels, same pipeline).
  auto recorded = car::CarCameras::create(open_drive(dir), o);
  ASSERT_TRUE(recorded);
  const auto reference = run_cameras(*recorded, 11.0);
  ASSERT_EQ(reference.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(out[0].cones.size(), reference[0].cones.size());
  for (std::size_t i = 0; i < out[0].cones.size(); ++i) {
    EXPECT_EQ(out[0].cones[i].position_m, reference[0].cones[i].position_m) << i;
    EXPECT_EQ(out[0].cones[i].color, reference[0].cones[i].color) << i;
  }
  EXPECT_EQ(out[0].arrival_ns, reference[0].arrival_ns);
  // Past the window the left frame goes alone; the late right frame is a group of its own.
  ASSERT_TRUE(src[0]->push(left[1]).ok());
  ASSERT_TRUE(pushed->poll(ms(10.056), out).ok());
  EXPECT_EQ(pushed->counts().frames, 3);
  EXPECT_EQ(pushed->counts().cone_frames, 2);
  ASSERT_TRUE(src[1]->push(right[1]).ok());
  ASSERT_TRUE(pushed->poll(ms(10.100), out).ok());
  EXPECT_EQ(pushed->counts().frames, 4);
  EXPECT_EQ(pushed->counts().cone_frames, 3);
  EXPECT_EQ(out.size(), 3u);
  EXPECT_FALSE(pushed->done()) << "open sources may still deliver";
  src[0]->close();
  src[1]->close();
  ASSERT_TRUE(pushed->poll(ms(10.2), out).ok());
  EXPECT_TRUE(pushed->done());
}

TEST(CarCameras, BadInputIsNamed) {
  const fs::path dir = fs::path(FSD_CAR_CAMERA_WORK) / "bad";
  render_drive(dir);
  EXPECT_EQ(car::CarCameras::create({}, {}).error().message(), "no cameras");
  {
    auto cams = open_drive(dir);
    cams[1].source.reset();
    EXPECT_EQ(car::CarCameras::create(std::move(cams), {}).error().message(), "camera 'right': no frame source");
  }
  {
    car::CarPerceptionOptions o;
    o.keypoint_sigma_px = 0.0;
    EXPECT_EQ(car::CarCameras::create(open_drive(dir), o).error().message(), "keypoint_sigma_px must be finite and > 0");
    o = {};
    o.centernet_model = (dir / "missing.onnx").string();
    EXPECT_EQ(car::CarCameras::create(open_drive(dir), o).error().code(), StatusCode::not_found);
  }
  {
    // Intrinsics for a full-size image: the 960x600 frames are refused, naming the camera.
    auto cams = open_drive(dir);
    cams[0].camera = perception::paper_near_camera(kCameraYaw, 1.0);
    auto c = car::CarCameras::create(std::move(cams), {});
    ASSERT_TRUE(c);
    std::vector<car::ConeFrameRecord> out;
    const Status s = c->poll(10'500'000'000, out);
    EXPECT_EQ(s.code(), StatusCode::invalid_argument);
    EXPECT_EQ(s.message(), "camera 'left': frame 0 is 960x600 px, the intrinsics say 1920x1200");
  }
  {
    // An image that is no image: the source's parse_error, naming the camera and file.
    std::ofstream(dir / "left" / "frame_000002.png", std::ios::trunc) << "not a png";
    auto c = car::CarCameras::create(open_drive(dir), {});
    ASSERT_TRUE(c);
    std::vector<car::ConeFrameRecord> out;
    Status s;
    for (std::int64_t t = 10'000'000'000; t < 11'000'000'000 && s.ok(); t += 10'000'000) s = c->poll(t, out);
    EXPECT_EQ(s.code(), StatusCode::parse_error);
    EXPECT_NE(s.message().find("camera 'left': "), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("frame_000002.png"), std::string::npos) << s.message();
  }
}

#ifdef FSD_CAR_EXE
// fsd-car --run with a configuration whose cameras are the image directories and whose
// CAN is a candump log: the stack runs, and cones.csv holds the true cones.
TEST(FsdCarRun, ImageDirectoryCamerasWriteTheTrueCones) {
  const fs::path dir = fs::path(FSD_CAR_CAMERA_WORK) / "cli";
  render_drive(dir);
  {
    // 10 ms of bus traffic from 9.99 s to 10.40 s: ASB status frames (ASMS off), enough
    // to tick the loop past every capture.
    std::ofstream log(dir / "can.log");
    for (int i = 0; i <= 41; ++i) {
      char line[96];
      std::snprintf(line, sizeof line, "(%.6f) can0 0A2#0000000000000000\n", 9.99 + 0.01 * i);
      log << line;
    }
  }
  std::ofstream yaml(dir / "car.yaml");
  yaml << "can:\n  log: can.log\n  dbc: " << fsd::testing::source_dir() << "/data/can/fsd.dbc\n"
       << "  replay: {original_timing: false}\nmission: {kind: autocross}\ncameras:\n";
  for (int k = 0; k < 2; ++k) {
    const auto& K = camera(k).intrinsics;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "  - name: %s\n    source: {type: images, path: %s}\n"
                  "    intrinsics: {fx: %.17g, fy: %.17g, cx: %.17g, cy: %.17g, k1: %.17g, k2: %.17g, width: %d, height: %d}\n"
                  "    mount: {position: {x_m: 0.5, y_m: 0.0, z_m: 1.0}, yaw_rad: %.17g, pitch_down_rad: 0.02}\n",
                  k == 0 ? "left" : "right", k == 0 ? "left" : "right", K.fx, K.fy, K.cx, K.cy, K.k1, K.k2, K.width,
                  K.height, k == 0 ? kCameraYaw : -kCameraYaw);
    yaml << buf;
  }
  yaml.close();
  const std::string cmd = std::string(FSD_CAR_EXE) + " --run " + (dir / "car.yaml").string() + " --out " +
                          (dir / "out").string() + " > " + (dir / "stdout.txt").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  auto stdout_text = car::read_text_file(dir / "stdout.txt");
  ASSERT_EQ(rc, 0) << (stdout_text ? *stdout_text : "");
  std::printf("%s", stdout_text->c_str());
  EXPECT_NE(stdout_text->find("cameras: 2, 12 images, 6 cone frames (6 handed to the stack)"), std::string::npos);
  auto text = car::read_text_file(dir / "out" / "cones.csv");
  ASSERT_TRUE(text) << text.error().message();
  auto frames = car::parse_cone_csv(*text);
  ASSERT_TRUE(frames) << frames.error().message();
  expect_good(match(*frames), kFrames);
  // The same cones as the library run (the pipeline is deterministic; cones.csv has 9 digits).
  auto cams = car::CarCameras::create(open_drive(dir), {});
  ASSERT_TRUE(cams);
  auto lib = run_cameras(*cams, 11.0);
  ASSERT_EQ(lib.size(), frames->size());
  // Both are in arrival order, which depends on the measured processing times.
  const auto by_capture = [](const auto& a, const auto& b) { return a.capture_s < b.capture_s; };
  std::sort(lib.begin(), lib.end(), by_capture);
  std::sort(frames->begin(), frames->end(), by_capture);
  for (std::size_t i = 0; i < lib.size(); ++i) {
    ASSERT_EQ(lib[i].cones.size(), (*frames)[i].cones.size());
    for (std::size_t j = 0; j < lib[i].cones.size(); ++j)
      EXPECT_LT((lib[i].cones[j].position_m - (*frames)[i].cones[j].position_m).norm(), 1e-6);
  }
  // The stack ran on every tick (states.csv) and the log holds rx and tx.
  auto states = car::read_text_file(dir / "out" / "states.csv");
  ASSERT_TRUE(states);
  EXPECT_GE(std::count(states->begin(), states->end(), '\n'), 40);

  // A device camera beside the replayed log is refused before anything is opened, naming
  // the camera (its steady-clock stamps are not the log's time; car_live_camera_test).
  std::ofstream dev(dir / "dev.yaml");
  dev << "can:\n  log: can.log\n  dbc: " << fsd::testing::source_dir() << "/data/can/fsd.dbc\ncameras:\n"
      << "  - {name: front, source: {type: device, path: /dev/video0}}\n";
  dev.close();
  const std::string cmd2 = std::string(FSD_CAR_EXE) + " --run " + (dir / "dev.yaml").string() + " --out " +
                           (dir / "out2").string() + " > " + (dir / "stdout2.txt").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd2.c_str())), 2);
  auto err = car::read_text_file(dir / "stdout2.txt");
  EXPECT_NE(err->find("cameras[0] 'front': a device camera stamps its frames with the host's steady clock"),
            std::string::npos)
      << *err;
}
#endif
