// SPDX-License-Identifier: MIT
// fsd::sim benchmarks.
//
// Sensor models: per physics step cost of GNSS, IMU, GSS and the cone detector
// as the runner calls them (poll() every step of a 1 kHz physics loop, most
// calls not due), the cost of one cone-detector frame on FSG19, and the
// detector's geometry step beside a naive reference (full trig per cone and
// camera, all-pairs occlusion with angles).
//
// Closed loop: a full 10-lap Trackdrive on FSG19 with the oracle driver and all
// sensors (counter realtime_factor = simulated seconds / CPU seconds; goal
// >= 200x), beside the same run without sensor simulation.
//
// Track input at scale (rings of n cones, 1 m apart per side): reading an EUFS
// file, ordering shuffled boundary lists, the whole rules checker, and the
// checker's kernels beside the all-pairs versions they replaced (lane width,
// boundary crossings, Track::lane_width_range_m).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "bench_ratio.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/sim/cone_detector_sim.hpp"
#include "fsd/sim/gnss_sim.hpp"
#include "fsd/sim/gss_sim.hpp"
#include "fsd/sim/imu_sim.hpp"
#include "fsd/sim/oracle_driver.hpp"
#include "fsd/sim/runner.hpp"
#include "fsd/sim/scenario.hpp"
#include "fsd/sim/track_rules.hpp"

namespace {

using namespace fsd;
using namespace fsd::sim;

// ---------------------------------------------------------------- sensor models

const Track& fsg19() {
  static const Track track = [] {
    auto t = io::builtin_track("FSG19");
    if (!t) std::abort();
    return *t;
  }();
  return track;
}

/// Poses along the lap: between each blue cone and its nearest yellow cone,
/// heading to the next such midpoint.
const std::vector<Pose2d>& lap_poses() {
  static const std::vector<Pose2d> poses = [] {
    const Track& t = fsg19();
    const auto& blue = t.of(ConeColor::blue);
    const auto& yellow = t.of(ConeColor::yellow);
    std::vector<Eigen::Vector2d> mid;
    for (const auto& b : blue) {
      const Coned* best = &yellow.front();
      for (const auto& y : yellow)
        if ((y.position - b.position).squaredNorm() < (best->position - b.position).squaredNorm()) best = &y;
      mid.push_back(0.5 * (b.position + best->position));
    }
    std::vector<Pose2d> p;
    for (std::size_t i = 0; i < mid.size(); ++i) {
      const Eigen::Vector2d d = mid[(i + 1) % mid.size()] - mid[i];
      p.push_back(Pose2d{mid[i].x(), mid[i].y(), std::atan2(d.y(), d.x())});
    }
    return p;
  }();
  return poses;
}

TruthSample truth_at(double t_s, const Pose2d& pose) {
  TruthSample s;
  s.t_s = t_s;
  s.pose = pose;
  s.velocity_mps = Eigen::Vector2d(12.0, 0.3);
  s.yaw_rate_radps = 0.5;
  s.accel_mps2 = Eigen::Vector2d(0.5, 6.0);
  return s;
}

/// poll() once per 1 kHz physics step; items = steps, counter = readings.
template <typename Sensor>
void run_per_step(benchmark::State& state, Sensor& sensor) {
  typename Sensor::Reading reading;
  if constexpr (std::is_same_v<Sensor, ConeDetectorSim>) sensor.reserve(reading);
  const auto& poses = lap_poses();
  std::int64_t n = 0, readings = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(n) * 1e-3;
    readings += sensor.poll(truth_at(t, poses[static_cast<std::size_t>(n / 50) % poses.size()]), reading);
    benchmark::DoNotOptimize(reading);
    ++n;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["readings_per_step"] = static_cast<double>(readings) / static_cast<double>(n);
}

void BM_GnssPerStep(benchmark::State& state) {
  GnssSim s = GnssSim::create({}, 1).value();
  run_per_step(state, s);
}
void BM_ImuPerStep(benchmark::State& state) {
  ImuSim s = ImuSim::create({}, 1).value();
  run_per_step(state, s);
}
void BM_GssPerStep(benchmark::State& state) {
  GssSim s = GssSim::create({}, 1).value();
  run_per_step(state, s);
}
void BM_ConeDetectorPerStep(benchmark::State& state) {
  ConeDetectorSimOptions o;
  o.occlusion = state.range(0) != 0;
  ConeDetectorSim s = ConeDetectorSim::create(o, fsg19(), 1).value();
  run_per_step(state, s);
}
BENCHMARK(BM_GnssPerStep);
BENCHMARK(BM_ImuPerStep);
BENCHMARK(BM_GssPerStep);
BENCHMARK(BM_ConeDetectorPerStep)->ArgName("occlusion")->Arg(0)->Arg(1);

/// One full detector frame (geometry, misses, noise, colour, false positives).
void BM_ConeDetectorFrame(benchmark::State& state) {
  ConeDetectorSimOptions o;
  o.occlusion = state.range(0) != 0;
  o.schedule.rate_hz = 1000.0;  // every 1 ms step is a frame
  ConeDetectorSim det = ConeDetectorSim::create(o, fsg19(), 1).value();
  ConeDetection out;
  det.reserve(out);
  const auto& poses = lap_poses();
  std::int64_t n = 0, cones = 0;
  for (auto _ : state) {
    det.poll(truth_at(static_cast<double>(n) * 1e-3, poses[static_cast<std::size_t>(n) % poses.size()]), out);
    cones += static_cast<std::int64_t>(out.cones.size());
    ++n;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["cones_per_frame"] = static_cast<double>(cones) / static_cast<double>(n);
}
BENCHMARK(BM_ConeDetectorFrame)->ArgName("occlusion")->Arg(0)->Arg(1);

/// Geometry step (which cones each camera sees), ours: early range rejection,
/// one sin/cos per frame, trig-free FOV test, sorted occlusion of candidates.
void BM_ConeSightings(benchmark::State& state) {
  ConeDetectorSimOptions o;
  o.occlusion = state.range(0) != 0;
  ConeDetectorSim det = ConeDetectorSim::create(o, fsg19(), 1).value();
  std::vector<ConeSighting> out;
  out.reserve(2 * det.world().size());
  const auto& poses = lap_poses();
  std::size_t i = 0, seen = 0;
  for (auto _ : state) {
    det.sightings(poses[i++ % poses.size()], out);
    seen += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["sightings"] = static_cast<double>(seen) / static_cast<double>(state.iterations());
}
/// Same result, naive: inverse_transform + hypot + atan2 for every cone and
/// camera, occlusion by testing every other cone with angles.
void BM_ConeSightingsNaive(benchmark::State& state) {
  ConeDetectorSimOptions o;
  o.occlusion = state.range(0) != 0;
  const auto world = world_cones(fsg19());
  std::vector<ConeSighting> out;
  out.reserve(2 * world.size());
  const auto& poses = lap_poses();
  std::size_t i = 0, seen = 0;
  for (auto _ : state) {
    out.clear();
    fsd::sim::detail::reference_sightings(o, world, poses[i++ % poses.size()], out);
    seen += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["sightings"] = static_cast<double>(seen) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ConeSightings)->ArgName("occlusion")->Arg(0)->Arg(1);
BENCHMARK(BM_ConeSightingsNaive)->ArgName("occlusion")->Arg(0)->Arg(1);
FSD_COMPARE("BM_ConeSightings/occlusion:0", "BM_ConeSightingsNaive/occlusion:0");
FSD_COMPARE("BM_ConeSightings/occlusion:1", "BM_ConeSightingsNaive/occlusion:1");

}  // namespace

// ----------------------------------------------------------------- closed loop

void BM_Trackdrive(benchmark::State& state) {
  const bool sensors = state.range(0) != 0;
  const auto track = fsd::io::builtin_track("FSG19");
  fsd::sim::RunOptions opt;
  opt.laps = 10;
  opt.simulate_sensors = sensors;
  const auto sc = fsd::sim::make_scenario(*track, fsd::sim::Discipline::trackdrive, opt.vehicle);
  if (!sc) {
    state.SkipWithError(sc.error().message().c_str());
    return;
  }
  double sim_s = 0.0;
  for (auto _ : state) {
    auto oracle = fsd::sim::OracleDriver::create(*sc->path, sc->profile, opt.vehicle).value();
    const auto r = fsd::sim::run(*sc, oracle, opt);
    if (!r.finished) state.SkipWithError("oracle did not finish");
    sim_s += r.sim_time_s;
    benchmark::DoNotOptimize(r.time_s);
  }
  state.counters["realtime_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Trackdrive)->ArgName("sensors")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(1);

// ------------------------------------------------------------ track input at scale

namespace {

/// A closed ring of n cones (n/2 per side, 1 m apart, lane 4 m), in driving order.
Track ring(std::size_t n) {
  Track t;
  t.name = "ring";
  t.closed = true;
  const std::size_t per_side = n / 2;
  const double r = static_cast<double>(per_side) / (2.0 * 3.141592653589793);
  for (std::size_t i = 0; i < per_side; ++i)
    for (auto [color, radius] : {std::pair{ConeColor::blue, r - 2.0}, std::pair{ConeColor::yellow, r + 2.0}}) {
      Coned c;
      c.color = color;
      const double a = 2.0 * 3.141592653589793 * static_cast<double>(i) / static_cast<double>(per_side);
      c.position = {radius * std::cos(a), radius * std::sin(a)};
      t.add(c);
    }
  t.start = {r, 0.0, 0.5 * 3.141592653589793};
  return t;
}

Track shuffled(Track t) {
  sim::detail::SplitMix64 rng(1);
  for (ConeColor c : {ConeColor::blue, ConeColor::yellow}) {
    auto& v = t.of(c);
    for (std::size_t i = v.size() - 1; i > 0; --i)
      std::swap(v[i], v[static_cast<std::size_t>(rng.uniform_int(0, static_cast<int>(i)))]);
  }
  return t;
}

void BM_ParseEufs(benchmark::State& state) {
  const Track t = ring(static_cast<std::size_t>(state.range(0)));
  std::string text = "tag,x,y,direction,x_variance,y_variance,xy_covariance\n";
  for (const auto& c : t.of(ConeColor::blue)) text += "blue," + std::to_string(c.position.x()) + "," + std::to_string(c.position.y()) + ",0,0,0,0\n";
  for (const auto& c : t.of(ConeColor::yellow)) text += "yellow," + std::to_string(c.position.x()) + "," + std::to_string(c.position.y()) + ",0,0,0,0\n";
  for (auto _ : state) {
    auto f = io::parse_track_file(text, "ring.csv");
    if (!f) state.SkipWithError(f.error().message().c_str());
    benchmark::DoNotOptimize(f);
  }
}

void BM_OrderShuffledBoundaries(benchmark::State& state) {
  const Track t = shuffled(ring(static_cast<std::size_t>(state.range(0))));
  const auto left = t.positions(ConeColor::blue), right = t.positions(ConeColor::yellow);
  for (auto _ : state) benchmark::DoNotOptimize(order_boundaries(left, right, t.start));
}

void BM_CheckTrackRules(benchmark::State& state) {
  const Track t = ring(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(check_track_rules(t));
}

sim::detail::Sides ring_sides(std::size_t n) {
  const Track t = ring(n);
  sim::detail::Sides s{sim::detail::make_boundary(t.of(ConeColor::blue), true), sim::detail::make_boundary(t.of(ConeColor::yellow), true)};
  sim::detail::compute_segment_curvature(s[0]);
  sim::detail::compute_segment_curvature(s[1]);
  return s;
}

void BM_LaneWidth(benchmark::State& state) {
  sim::detail::Sides s = ring_sides(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    sim::detail::compute_width(s[0], s[1], 0.2, 50.0);
    benchmark::DoNotOptimize(s[0].width.data());
  }
}

/// Baseline: every cone against every opposite segment in the lap window.
void BM_LaneWidthAllPairs(benchmark::State& state) {
  sim::detail::Sides s = ring_sides(static_cast<std::size_t>(state.range(0)));
  const sim::detail::Boundary &a = s[0], &o = s[1];
  std::vector<double> w(a.n());
  for (auto _ : state) {
    for (std::size_t i = 0; i < a.n(); ++i) {
      w[i] = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < o.segments(); ++j) {
        double df = std::abs(a.s[i] / a.length - o.s[j] / o.length);
        df = std::min(df, 1.0 - df);
        if (df > 0.2) continue;
        w[i] = std::min(w[i], sim::detail::point_arc_distance(a.p[i], o.p[j], o.p[o.next(j)], o.seg_kappa[j]));
      }
    }
    benchmark::DoNotOptimize(w.data());
  }
}

void BM_Crossings(benchmark::State& state) {
  const sim::detail::Sides s = ring_sides(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(sim::detail::find_crossings(s, 20));
}

/// Baseline: every segment pair of both boundaries.
void BM_CrossingsAllPairs(benchmark::State& state) {
  const sim::detail::Sides s = ring_sides(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    std::size_t n = 0;
    for (int k = 0; k < 2; ++k)
      for (int m = k; m < 2; ++m)
        for (std::size_t i = 0; i < s[k].segments(); ++i)
          for (std::size_t j = k == m ? i + 2 : 0; j < s[m].segments(); ++j)
            n += sim::detail::segments_intersect(s[k].p[i], s[k].p[s[k].next(i)], s[m].p[j], s[m].p[s[m].next(j)]);
    benchmark::DoNotOptimize(n);
  }
}

void BM_LaneWidthRange(benchmark::State& state) {
  const Track t = ring(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(t.lane_width_range_m());
}

/// Baseline: Track::lane_width_range_m before the k-d tree (nearest by scanning).
void BM_LaneWidthRangeAllPairs(benchmark::State& state) {
  const Track t = ring(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
    for (ConeColor from : {ConeColor::blue, ConeColor::yellow})
      for (const auto& a : t.of(from)) {
        double nearest = std::numeric_limits<double>::infinity();
        for (const auto& b : t.of(from == ConeColor::blue ? ConeColor::yellow : ConeColor::blue))
          nearest = std::min(nearest, (a.position - b.position).norm());
        lo = std::min(lo, nearest);
        hi = std::max(hi, nearest);
      }
    benchmark::DoNotOptimize(lo + hi);
  }
}

}  // namespace

BENCHMARK(BM_ParseEufs)->Arg(2'000)->Arg(100'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OrderShuffledBoundaries)->Arg(2'000)->Arg(100'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CheckTrackRules)->Arg(200)->Arg(2'000)->Arg(20'000)->Arg(100'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LaneWidth)->Arg(200)->Arg(2'000)->Arg(20'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LaneWidthAllPairs)->Arg(200)->Arg(2'000)->Arg(20'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Crossings)->Arg(200)->Arg(2'000)->Arg(20'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CrossingsAllPairs)->Arg(200)->Arg(2'000)->Arg(20'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LaneWidthRange)->Arg(200)->Arg(20'000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LaneWidthRangeAllPairs)->Arg(200)->Arg(20'000)->Unit(benchmark::kMillisecond);
FSD_COMPARE("BM_LaneWidth/200", "BM_LaneWidthAllPairs/200");
FSD_COMPARE("BM_LaneWidth/2000", "BM_LaneWidthAllPairs/2000");
FSD_COMPARE("BM_LaneWidth/20000", "BM_LaneWidthAllPairs/20000");
FSD_COMPARE("BM_Crossings/200", "BM_CrossingsAllPairs/200");
FSD_COMPARE("BM_Crossings/2000", "BM_CrossingsAllPairs/2000");
FSD_COMPARE("BM_Crossings/20000", "BM_CrossingsAllPairs/20000");
FSD_COMPARE("BM_LaneWidthRange/200", "BM_LaneWidthRangeAllPairs/200");
FSD_COMPARE("BM_LaneWidthRange/20000", "BM_LaneWidthRangeAllPairs/20000");

FSD_BENCHMARK_MAIN();
