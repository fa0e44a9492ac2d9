// SPDX-License-Identifier: MIT
// Perception benchmarks (issue 9): the ConeFitter per cone beside cv::solvePnP on the
// same keypoints, RANSAC ground plane on a 100k-point cloud beside scoring every
// hypothesis on the full cloud, and the classical colour detector on a 1920x1200 frame.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "bench_ratio.hpp"
#include "fsd/perception.hpp"
#include "fsd/perception/reference_cameras.hpp"
#include "fsd/vision.hpp"

namespace {

using namespace fsd;
using namespace fsd::perception;

PinholeCamera near_camera() {
  PinholeCamera c;
  c.intrinsics.fx = c.intrinsics.fy = 1371.0;
  c.intrinsics.k1 = -0.05;
  c.intrinsics.k2 = 0.01;
  c.R_vehicle_camera = camera_to_vehicle_rotation(0.0, 0.02);
  c.t_vehicle_camera = Eigen::Vector3d(0.5, 0.0, 1.0);
  return c;
}

/// 64 noisy detections of small cones at 3..20 m.
struct ConeSet {
  PinholeCamera cam = near_camera();
  std::vector<Detection> dets;
  std::vector<double> depths;
  ConeSet() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> r(3.0, 20.0), b(-0.45, 0.45);
    std::normal_distribution<double> n(0.0, 1.5), u(0.0, 1.0);
    while (dets.size() < 64) {
      const double range = r(rng), bearing = b(rng);
      const Eigen::Vector3d base(0.5 + range * std::cos(bearing), range * std::sin(bearing), 0.0);
      auto d = project_cone(cam, ConeColor::blue, base);
      if (!d) continue;
      for (auto& k : d->keypoints) k += Eigen::Vector2d(n(rng), n(rng));
      const double z = cone_depth(cam, ConeColor::blue, base);
      dets.push_back(*d);
      depths.push_back(z + 0.4 * (z / 20) * (z / 20) * u(rng));
    }
  }
};

void BM_ConeFitterKeypointsAndDepth(benchmark::State& state) {
  const ConeSet s;
  const ConeFitter fitter = ConeFitter::create(s.cam).value();
  std::size_t i = 0;
  for (auto _ : state) {
    const ConeFit f = fitter.fit(s.dets[i % 64], ConeSize::small, s.depths[i % 64]);
    benchmark::DoNotOptimize(f.position);
    ++i;
  }
}
BENCHMARK(BM_ConeFitterKeypointsAndDepth);

void BM_ConeFitterMono(benchmark::State& state) {
  const ConeSet s;
  const ConeFitter fitter = ConeFitter::create(s.cam).value();
  std::size_t i = 0;
  for (auto _ : state) {
    const ConeFit f = fitter.fit(s.dets[i % 64], ConeSize::small);
    benchmark::DoNotOptimize(f.position);
    ++i;
  }
}
BENCHMARK(BM_ConeFitterMono);

void BM_SolvePnP(benchmark::State& state) {
  const ConeSet s;
  std::size_t i = 0;
  for (auto _ : state) {
    auto p = vision::solve_pnp_cone(s.cam, s.dets[i % 64], ConeSize::small);
    benchmark::DoNotOptimize(p);
    ++i;
  }
}
BENCHMARK(BM_SolvePnP);
FSD_COMPARE("BM_ConeFitterKeypointsAndDepth", "BM_SolvePnP");
FSD_COMPARE("BM_ConeFitterMono", "BM_SolvePnP");

/// Stereo-like cloud: 60 % ground (1 cm noise), 40 % obstacles.
std::vector<Eigen::Vector3d> cloud(std::size_t n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = 2 + 30 * u(rng), y = -10 + 20 * u(rng);
    pts.emplace_back(x, y, i % 5 < 3 ? noise(rng) : 0.1 + 1.5 * u(rng));
  }
  return pts;
}

void BM_GroundPlaneRansac(benchmark::State& state) {
  const auto pts = cloud(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    const auto r = fit_ground_plane(pts);
    benchmark::DoNotOptimize(r.plane);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_GroundPlaneRansac)->Arg(100000)->Unit(benchmark::kMillisecond);

/// Baseline: classic RANSAC scoring every hypothesis on the whole cloud.
void BM_GroundPlaneRansacFullScoring(benchmark::State& state) {
  const auto pts = cloud(static_cast<std::size_t>(state.range(0)));
  GroundPlaneOptions o;
  o.score_sample_size = pts.size();
  for (auto _ : state) {
    const auto r = fit_ground_plane(pts, o);
    benchmark::DoNotOptimize(r.plane);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_GroundPlaneRansacFullScoring)->Arg(100000)->Unit(benchmark::kMillisecond);
FSD_COMPARE("BM_GroundPlaneRansac/100000", "BM_GroundPlaneRansacFullScoring/100000");

/// A rendered frame of a straight with 14 cones, seen by `camera`.
vision::SyntheticFrame render_straight(const PinholeCamera& camera) {
  vision::SyntheticCamera sc = vision::SyntheticCamera::create(camera).value();
  std::vector<vision::SceneCone> cones;
  for (double x = 3.5; x < 21.0; x += 3.0) {
    cones.push_back({ConeColor::blue, {x, 1.6, 0.0}});
    cones.push_back({ConeColor::yellow, {x, -1.6, 0.0}});
  }
  cones.push_back({ConeColor::orange_big, {11.0, 2.8, 0.0}});
  cones.push_back({ConeColor::orange_big, {11.0, -2.8, 0.0}});
  vision::SyntheticFrame frame;
  (void)sc.render(cones, frame);
  return frame;
}

/// A 1920x1200 frame with 14 cones.
struct Frame {
  vision::SyntheticFrame frame = render_straight(near_camera());
};

/// The classical colour detector on one rendered frame, again and again.
void run_colour_detector(benchmark::State& state, const cv::Mat& image) {
  vision::ColourConeDetector det;
  std::vector<Detection> out;
  for (auto _ : state) {
    (void)det.detect(image, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["cones"] = static_cast<double>(out.size());
}

void BM_ColourDetector1920x1200(benchmark::State& state) {
  const Frame f;
  run_colour_detector(state, f.frame.image);
}
BENCHMARK(BM_ColourDetector1920x1200)->Unit(benchmark::kMillisecond);

// fsd-sim's camera frames (960x600, 14 cones): the classical detector and the shipped
// CenterNet model (data/models/cone_centernet.onnx; resize to 512x320, cv::dnn forward,
// decode), both on one thread.
struct HalfFrame {
  vision::SyntheticFrame frame = render_straight(paper_near_camera(0.0, 0.5));
};

void BM_ColourDetector960x600(benchmark::State& state) {
  cv::setNumThreads(1);
  const HalfFrame f;
  run_colour_detector(state, f.frame.image);
}
BENCHMARK(BM_ColourDetector960x600)->Unit(benchmark::kMillisecond);

void BM_ConeNet960x600(benchmark::State& state) {
  cv::setNumThreads(1);
  const HalfFrame f;
  auto det = vision::CenterNetDetector::load(FSD_SOURCE_DIR "/data/models/cone_centernet.onnx",
                                             vision::cone_net_options());
  if (!det) {
    state.SkipWithError(det.error().to_string().c_str());
    return;
  }
  std::vector<Detection> out;
  for (auto _ : state) {
    (void)(*det)->detect(vision::image_view(f.frame.image), out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["cones"] = static_cast<double>(out.size());
}
BENCHMARK(BM_ConeNet960x600)->Unit(benchmark::kMillisecond);
FSD_COMPARE("BM_ConeNet960x600", "BM_ColourDetector960x600");

void BM_DepthCluster(benchmark::State& state) {
  const Frame f;
  DepthClusterer c;
  const auto view = vision::depth_view(f.frame.depth);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto e = c.estimate(view, f.frame.truth[i % f.frame.truth.size()].box);
    benchmark::DoNotOptimize(e.depth_m);
    ++i;
  }
}
BENCHMARK(BM_DepthCluster);

void BM_RenderFrame1920x1200(benchmark::State& state) {
  vision::SyntheticCamera sc = vision::SyntheticCamera::create(near_camera()).value();
  std::vector<vision::SceneCone> cones;
  for (double x = 3.5; x < 21.0; x += 3.0) {
    cones.push_back({ConeColor::blue, {x, 1.6, 0.0}});
    cones.push_back({ConeColor::yellow, {x, -1.6, 0.0}});
  }
  vision::SyntheticFrame frame;
  for (auto _ : state) {
    (void)sc.render(cones, frame);
    benchmark::DoNotOptimize(frame.image.data);
  }
}
BENCHMARK(BM_RenderFrame1920x1200)->Unit(benchmark::kMillisecond);

}  // namespace

FSD_BENCHMARK_MAIN();
