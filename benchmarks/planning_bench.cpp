// SPDX-License-Identifier: MIT
// Gate-tree search vs an exhaustive search of the same depth (same gates, same costs,
// same limits; every feasible gate expanded instead of the cheapest 3), in one run.
// Each tree benchmark also times the exhaustive search on the same input and reports
// `speedup` = exhaustive CPU time / tree CPU time (both measured on the same input).
//
// FSD_COMPARE pairs each tree benchmark with its exhaustive twin, so the speed-up is also
// printed at the end of the run.
//
// Inputs come from FSG19 (the track compiled into fsd::io): local views = the N cones
// nearest to the start pose (vehicle frame); full map = every cone from the start pose.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_ratio.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/planning.hpp"

namespace {

using fsd::Coned;
using fsd::Pose2d;
using fsd::planning::GateTreeCapacity;
using fsd::planning::GateTreePlanner;

// A benchmark input that failed to load would time an empty search: stop instead.
[[noreturn]] void no_input(const std::string& why) {
  std::fprintf(stderr, "fsd_planning_bench: %s\n", why.c_str());
  std::exit(1);
}

// FSG19's blue and yellow cones, from the track compiled into fsd::io.
std::vector<Coned> read_fsg19() {
  const auto track = fsd::io::builtin_track("FSG19");
  if (!track) no_input(track.error().message());
  std::vector<Coned> cones = track->of(fsd::ConeColor::blue);
  const auto& yellow = track->of(fsd::ConeColor::yellow);
  cones.insert(cones.end(), yellow.begin(), yellow.end());
  if (cones.empty()) no_input("FSG19 has no blue or yellow cones");
  return cones;
}

const std::vector<Coned>& fsg19() {
  static const std::vector<Coned> c = read_fsg19();
  return c;
}

// The n cones nearest to the start pose (0, 0, 0), in its frame (FSG19's start pose is
// the origin). 120 cones reach ~60 m around the car, a long-range view.
std::vector<Coned> local_view(std::size_t n) {
  std::vector<Coned> ahead = fsg19();
  std::sort(ahead.begin(), ahead.end(), [](const Coned& a, const Coned& b) {
    return a.position.squaredNorm() < b.position.squaredNorm();
  });
  ahead.resize(std::min(n, ahead.size()));
  return ahead;
}

GateTreePlanner planner_for(std::size_t n) {
  GateTreeCapacity cap;
  cap.max_cones = std::max<std::size_t>(n, 2);
  cap.max_gates = n * n / 2 + 1;
  return std::move(*GateTreePlanner::create({}, cap));
}

// Thread CPU time per call (the machine may be shared, so not wall time).
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}
template <bool kExhaustive>
double time_once_us(GateTreePlanner& p, const std::vector<Coned>& cones, int reps) {
  const double t0 = thread_cpu_us();
  for (int i = 0; i < reps; ++i) {
    auto r = kExhaustive ? p.search_exhaustive(cones, Pose2d{}) : p.search(cones, Pose2d{});
    benchmark::DoNotOptimize(r);
  }
  return (thread_cpu_us() - t0) / reps;
}

void set_counters(benchmark::State& state, GateTreePlanner& p, const std::vector<Coned>& cones,
                  bool exhaustive_too, int brute_reps) {
  const auto r = p.search(cones, Pose2d{});
  state.counters["cones"] = static_cast<double>(cones.size());
  state.counters["gates"] = static_cast<double>(p.gates().size());
  state.counters["path_gates"] = static_cast<double>(r.gate_count());
  state.counters["closed"] = r.closed() ? 1.0 : 0.0;
  state.counters["one_boundary"] = r.outcome == fsd::planning::SearchOutcome::one_boundary ? 1.0 : 0.0;
  if (exhaustive_too) {
    const double tree = time_once_us<false>(p, cones, 50);
    const double brute = time_once_us<true>(p, cones, brute_reps);
    state.counters["exhaustive_us"] = brute;
    state.counters["speedup"] = brute / tree;
  }
}

void BM_LocalTree(benchmark::State& state) {
  const auto cones = local_view(static_cast<std::size_t>(state.range(0)));
  auto p = planner_for(cones.size());
  for (auto _ : state) {
    auto r = p.search(cones, Pose2d{});
    benchmark::DoNotOptimize(r);
  }
  set_counters(state, p, cones, true, 3);
}
BENCHMARK(BM_LocalTree)->Arg(20)->Arg(30)->Arg(60)->Arg(120)->Unit(benchmark::kMicrosecond);

void BM_LocalExhaustive(benchmark::State& state) {
  const auto cones = local_view(static_cast<std::size_t>(state.range(0)));
  auto p = planner_for(cones.size());
  for (auto _ : state) {
    auto r = p.search_exhaustive(cones, Pose2d{});
    benchmark::DoNotOptimize(r);
  }
  set_counters(state, p, cones, false, 0);
}
BENCHMARK(BM_LocalExhaustive)->Arg(20)->Arg(30)->Arg(60)->Arg(120)->Unit(benchmark::kMicrosecond);

void BM_FullMapTreeFSG19(benchmark::State& state) {
  const auto& cones = fsg19();
  auto p = planner_for(cones.size());
  for (auto _ : state) {
    auto r = p.search(cones, Pose2d{});
    benchmark::DoNotOptimize(r);
  }
  set_counters(state, p, cones, true, 1);
}
BENCHMARK(BM_FullMapTreeFSG19)->Unit(benchmark::kMillisecond);

void BM_FullMapExhaustiveFSG19(benchmark::State& state) {
  const auto& cones = fsg19();
  auto p = planner_for(cones.size());
  for (auto _ : state) {
    auto r = p.search_exhaustive(cones, Pose2d{});
    benchmark::DoNotOptimize(r);
  }
  set_counters(state, p, cones, false, 0);
}
BENCHMARK(BM_FullMapExhaustiveFSG19)->Unit(benchmark::kMillisecond);

// EUFS comp_2021 (data/tracks/eufs_sim/comp_2021.csv, read with fsd::io):
// rows of cones 1.7 m apart, so the boundary-edge test (GateTreeOptions::boundary_edge_m)
// has edges to check, unlike FSG19's 5 m spacing. The n cones nearest to car_start, in its
// frame; Arg(1) = 0 runs with the boundary edges off (weight_boundary_crossing = 0), the
// cost before they were added, in the same run; Arg(1) = 2 with the edges on and every
// colour unknown (colour-blind: the search also builds the colour-blind row and tests the
// path against it).
std::vector<Coned> eufs_local_view(std::size_t n) {
  const auto path = std::filesystem::path(FSD_SOURCE_DIR) / "data/tracks/eufs_sim/comp_2021.csv";
  const auto track = fsd::io::read_track(path);
  if (!track) no_input(track.error().message());
  std::vector<Coned> cones;
  for (const auto& of_colour : track->cones)
    for (Coned k : of_colour) {
      k.position = track->start.inverse_transform(k.position);
      cones.push_back(k);
    }
  if (cones.size() < n) no_input(path.string() + ": fewer cones than the benchmark asks for");
  std::sort(cones.begin(), cones.end(), [](const Coned& a, const Coned& b) {
    return a.position.squaredNorm() < b.position.squaredNorm();
  });
  cones.resize(n);
  return cones;
}

void BM_LocalTreeEufs(benchmark::State& state) {
  auto cones = eufs_local_view(static_cast<std::size_t>(state.range(0)));
  if (state.range(1) == 2)
    for (Coned& k : cones) k.color = fsd::ConeColor::unknown;
  GateTreeCapacity cap;
  cap.max_cones = std::max<std::size_t>(cones.size(), 2);
  cap.max_gates = cones.size() * cones.size() / 2 + 1;
  fsd::planning::GateTreeOptions o;
  if (state.range(1) == 0) o.weight_boundary_crossing = 0.0;
  auto p = std::move(*GateTreePlanner::create(o, cap));
  for (auto _ : state) {
    auto r = p.search(cones, Pose2d{});
    benchmark::DoNotOptimize(r);
  }
  set_counters(state, p, cones, false, 0);
}
BENCHMARK(BM_LocalTreeEufs)
    ->Args({20, 1})
    ->Args({20, 0})
    ->Args({20, 2})
    ->Args({60, 1})
    ->Args({60, 0})
    ->Args({60, 2})
    ->Unit(benchmark::kMicrosecond);

// The spline the MPC evaluates: position + heading + curvature, and a windowed projection.
void BM_SplineEvaluate(benchmark::State& state) {
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * 3.141592653589793 * k / 64;
    pts.push_back({40 * std::cos(a), 25 * std::sin(a)});
  }
  const auto s = *fsd::planning::CenterlineSpline::fit(pts, true);
  double t = 0;
  for (auto _ : state) {
    t += 0.37;
    benchmark::DoNotOptimize(s.position(t));
    benchmark::DoNotOptimize(s.heading(t));
    benchmark::DoNotOptimize(s.curvature(t));
    benchmark::DoNotOptimize(s.project(Eigen::Vector2d(s.position(t) + Eigen::Vector2d(0.3, 0.2)), t, 5.0));
  }
}
BENCHMARK(BM_SplineEvaluate);

}  // namespace

FSD_COMPARE("BM_LocalTree/20", "BM_LocalExhaustive/20");
FSD_COMPARE("BM_LocalTree/30", "BM_LocalExhaustive/30");
FSD_COMPARE("BM_LocalTree/60", "BM_LocalExhaustive/60");
FSD_COMPARE("BM_LocalTree/120", "BM_LocalExhaustive/120");
FSD_COMPARE("BM_FullMapTreeFSG19", "BM_FullMapExhaustiveFSG19");
FSD_COMPARE("BM_LocalTreeEufs/20/1", "BM_LocalTreeEufs/20/0");
FSD_COMPARE("BM_LocalTreeEufs/60/1", "BM_LocalTreeEufs/60/0");

FSD_BENCHMARK_MAIN();
