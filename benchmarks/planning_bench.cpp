// SPDX-License-Identifier: MIT
// Gate-tree search vs an exhaustive search of the same depth (same gates, same costs,
// same limits; every feasible gate expanded instead of the cheapest 3), in one run.
// Each tree benchmark also times the exhaustive search on the same input and reports
// `speedup` = exhaustive CPU time / tree CPU time (both measured on the same input).
//
// Inputs come from PacSim's FSG19 layout (data/tracks/pacsim/FSG19.yaml, read here with a
// tiny parser: the library does no I/O): local views = the N cones nearest to the start
// pose (vehicle frame); full map = every cone from the start pose.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fsd/planning.hpp"

namespace {

using fsd::Coned;
using fsd::Pose2d;
using fsd::planning::GateTreeCapacity;
using fsd::planning::GateTreePlanner;

std::filesystem::path data_dir() {
  if (const char* d = std::getenv("FSD_DATA_DIR")) return d;
  return std::filesystem::path(__FILE__).parent_path().parent_path() / "data";
}

// PacSim YAML: "- position: [x, y, z]" followed by "class: blue|yellow|...".
std::vector<Coned> read_fsg19() {
  std::ifstream in(data_dir() / "tracks/pacsim/FSG19.yaml");
  std::vector<Coned> cones;
  std::string line;
  Eigen::Vector2d pos = Eigen::Vector2d::Zero();
  bool have = false, lists = false;
  while (std::getline(in, line)) {
    const auto f = line.find_first_not_of(' ');
    if (f == std::string::npos) continue;
    const std::string l = line.substr(f);
    if (l == "left:" || l == "right:") lists = true;
    if (l.rfind("- position: [", 0) == 0 && lists) {
      std::stringstream ss(l.substr(13));
      char c;
      ss >> pos.x() >> c >> pos.y();
      have = true;
    } else if (l.rfind("class: ", 0) == 0 && have) {
      Coned k;
      k.position = pos;
      const std::string cls = l.substr(7);
      k.color = cls == "blue" ? fsd::ConeColor::blue : cls == "yellow" ? fsd::ConeColor::yellow
                                                                       : fsd::ConeColor::unknown;
      if (cls == "blue" || cls == "yellow") cones.push_back(k);
      have = false;
    }
  }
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

// EUFS comp_2021 (data/tracks/eufs_sim/comp_2021.csv: tag,x,y,...; a car_start row):
// rows of cones 1.7 m apart, so the boundary-edge test (GateTreeOptions::boundary_edge_m)
// has edges to check, unlike FSG19's 5 m spacing. The n cones nearest to car_start, in its
// frame; Arg(1) = 0 runs with the boundary edges off (weight_boundary_crossing = 0), the
// cost before they were added, in the same run; Arg(1) = 2 with the edges on and every
// colour unknown (colour-blind: the search also builds the colour-blind row and tests the
// path against it).
std::vector<Coned> eufs_local_view(std::size_t n) {
  std::ifstream in(data_dir() / "tracks/eufs_sim/comp_2021.csv");
  std::vector<Coned> cones;
  Pose2d start{};
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string tag, xs, ys, hs;
    std::getline(ss, tag, ',');
    std::getline(ss, xs, ',');
    std::getline(ss, ys, ',');
    std::getline(ss, hs, ',');
    if (tag.empty() || xs.empty() || ys.empty()) continue;
    if (tag == "car_start") {
      start = {std::stod(xs), std::stod(ys), std::stod(hs)};
      continue;
    }
    Coned k;
    k.position = {std::stod(xs), std::stod(ys)};
    k.color = tag == "blue" ? fsd::ConeColor::blue : tag == "yellow" ? fsd::ConeColor::yellow
                                                                     : fsd::ConeColor::orange_big;
    cones.push_back(k);
  }
  for (Coned& k : cones) k.position = start.inverse_transform(k.position);
  std::sort(cones.begin(), cones.end(), [](const Coned& a, const Coned& b) {
    return a.position.squaredNorm() < b.position.squaredNorm();
  });
  cones.resize(std::min(n, cones.size()));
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

BENCHMARK_MAIN();
