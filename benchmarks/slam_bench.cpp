// SPDX-License-Identifier: MIT
// FastSLAM: one filter cycle (predict + update with 20 observations, then
// resampling) for N particles x M mapped cones, on the shared copy-on-write
// map and on the naive per-particle vectors, in the same run. Resampling is
// forced every cycle (resample_threshold = 1) so the map copies it causes are
// always in the figure: the worst case of the naive map. Speed-ups are printed
// at the end (FSD_COMPARE).
//
// World: M cones on a 3 m x 4 m grid around the car (a dense map, about one
// cone per grid cell), the car in the middle facing +x; the 20 observations
// are the 20 nearest cones ahead within 10 m, with 5 cm noise, the same every
// cycle. Before timing, a few cycles let the particles' maps diverge.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bench_ratio.hpp"
#include "fsd/slam.hpp"

namespace {
using namespace fsd::slam;

struct World {
  std::vector<fsd::Coned> cones;
  std::vector<ConeObservation> obs;
};

World make_world(int m) {
  World w;
  const int cols = static_cast<int>(std::ceil(std::sqrt(m * 4.0 / 3.0)));
  for (int i = 0; static_cast<int>(w.cones.size()) < m; ++i) {
    fsd::Coned c;
    c.position = {3.0 * (i % cols - cols / 2) + 0.3, 4.0 * (i / cols - (m / cols) / 2) + 0.2};
    w.cones.push_back(c);
  }
  std::vector<std::pair<double, Eigen::Vector2d>> ahead;
  for (const auto& c : w.cones)
    if (c.position.x() > 1.0 && c.position.norm() < 10.0) ahead.push_back({c.position.norm(), c.position});
  std::sort(ahead.begin(), ahead.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  SlamRandom rng(1);
  for (std::size_t k = 0; k < ahead.size() && w.obs.size() < 20; ++k) {
    ConeObservation o;
    o.position_m = ahead[k].second + Eigen::Vector2d(rng.normal(0.05), rng.normal(0.05));
    o.covariance_m2 = Eigen::Matrix2d::Identity() * 0.05 * 0.05;
    w.obs.push_back(o);
  }
  return w;
}

template <typename Slam>
void BM_Cycle(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int m = static_cast<int>(state.range(1));
  const World w = make_world(m);
  FastSlamOptions o;
  o.particles = n;
  o.resample_threshold = 1.0;  // resample every cycle
  auto made = Slam::create(o);
  if (!made) {
    state.SkipWithError(made.error().message().c_str());
    return;
  }
  Slam& f = *made;
  f.reserve_map(static_cast<std::size_t>(m) + 64);
  (void)f.reset({0, 0, 0}, 0.02, 0.002);
  (void)f.seed_map(w.cones, 0.05);
  for (int k = 0; k < 5; ++k) {
    (void)f.predict(0.05, 0.0, 0.0, 0.0);
    (void)f.update(w.obs);
  }
  for (auto _ : state) {
    (void)f.predict(0.05, 0.0, 0.0, 0.0);
    auto r = f.update(w.obs);
    benchmark::DoNotOptimize(r);
  }
  state.counters["cones"] = static_cast<double>(f.best_map_size());
}

void grid(benchmark::internal::Benchmark* b) {
  for (int n : {100, 500, 1000, 2000})
    for (int m : {100, 300, 1000}) b->Args({n, m});
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK_TEMPLATE(BM_Cycle, FastSlam)->Apply(grid);
BENCHMARK_TEMPLATE(BM_Cycle, NaiveFastSlam)->Apply(grid);

#define SLAM_PAIR(n, m) \
  FSD_COMPARE("BM_Cycle<FastSlam>/" #n "/" #m, "BM_Cycle<NaiveFastSlam>/" #n "/" #m)
SLAM_PAIR(100, 100);
SLAM_PAIR(100, 300);
SLAM_PAIR(100, 1000);
SLAM_PAIR(500, 100);
SLAM_PAIR(500, 300);
SLAM_PAIR(500, 1000);
SLAM_PAIR(1000, 100);
SLAM_PAIR(1000, 300);
SLAM_PAIR(1000, 1000);
SLAM_PAIR(2000, 100);
SLAM_PAIR(2000, 300);
SLAM_PAIR(2000, 1000);

}  // namespace

FSD_BENCHMARK_MAIN();
