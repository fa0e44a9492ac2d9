// SPDX-License-Identifier: MIT
// Racing lines on FSG19 (301 m) and generated track 2 (316 m), each beside its baseline in
// the same run:
//  * the minimum-curvature line (Gauss-Newton + sparse interior-point box QP) against
//    NLopt's L-BFGS with bounds on the same objective (sum of squared Menger curvatures,
//    the same analytic gradient, stopped at the same energy);
//  * one lap-time gradient by the adjoint sweep against central differences;
//  * the minimum-time line with the curvature metric against the same projected L-BFGS
//    with the identity metric (same stopping rule; the lap times are counters).
// The lane from the cones is timed alone.
#include <benchmark/benchmark.h>
#include <nlopt.hpp>

#include <vector>

#include "bench_ratio.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/planning/min_time_line.hpp"
#include "fsd/sim/track_centerline.hpp"
#include "fsd/sim/track_generator.hpp"

namespace {

using fsd::planning::RaceLane;

struct Layout {
  std::vector<Eigen::Vector2d> centre, left, right;
  RaceLane lane;
};

const Layout& layout(int which) {
  static const Layout layouts[2] = {[] {
    Layout l;
    const fsd::Track t = *fsd::io::builtin_track("FSG19");
    const auto centerline = fsd::sim::centerline_from_cones(t);
    for (const auto& p : *centerline) l.centre.emplace_back(p.x, p.y);
    l.left = t.positions(fsd::ConeColor::blue), l.right = t.positions(fsd::ConeColor::yellow);
    l.lane = *fsd::planning::make_race_lane(l.centre, true, l.left, l.right, fsd::VehicleParams{});
    return l;
  }(), [] {
    Layout l;
    const fsd::Track t = *fsd::sim::generate_track(2);
    for (const auto& p : *t.centerline) l.centre.emplace_back(p.x, p.y);
    l.left = t.positions(fsd::ConeColor::blue), l.right = t.positions(fsd::ConeColor::yellow);
    l.lane = *fsd::planning::make_race_lane(l.centre, true, l.left, l.right, fsd::VehicleParams{});
    return l;
  }()};
  return layouts[which];
}

void BM_RaceLane(benchmark::State& state) {
  const Layout& l = layout(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(fsd::planning::make_race_lane(l.centre, true, l.left, l.right, {}));
  state.counters["samples"] = static_cast<double>(l.lane.size());
}
BENCHMARK(BM_RaceLane)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_MinCurvatureLine(benchmark::State& state) {
  const Layout& l = layout(static_cast<int>(state.range(0)));
  fsd::planning::RaceLine line;
  for (auto _ : state) line = *fsd::planning::min_curvature_line(l.lane, {});
  fsd::planning::DiscreteLineGeometry g;
  state.counters["energy"] = fsd::planning::curvature_energy(l.lane, line.offset_m, g);
  state.counters["lap_s"] = line.profile.lap_s;
}
BENCHMARK(BM_MinCurvatureLine)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// NLopt L-BFGS (bounds) on sum kappa^2 until it reaches the Gauss-Newton line's energy.
void BM_MinCurvatureNlopt(benchmark::State& state) {
  const Layout& l = layout(static_cast<int>(state.range(0)));
  const RaceLane& lane = l.lane;
  fsd::planning::DiscreteLineGeometry g;
  const double target = fsd::planning::curvature_energy(lane, fsd::planning::min_curvature_line(lane, {})->offset_m, g);
  const std::size_t n = lane.size();
  auto energy = [](const std::vector<double>& x, std::vector<double>& grad, void* data) {
    auto* ln = static_cast<const RaceLane*>(data);
    fsd::planning::DiscreteLineGeometry geo;
    geo.compute(*ln, x, !grad.empty());
    double e = 0.0;
    const std::size_t m = x.size();
    if (!grad.empty()) std::fill(grad.begin(), grad.end(), 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      e += geo.kappa[i] * geo.kappa[i];
      if (grad.empty()) continue;
      grad[(i + m - 1) % m] += 2.0 * geo.kappa[i] * geo.dk[i][0];
      grad[i] += 2.0 * geo.kappa[i] * geo.dk[i][1];
      grad[(i + 1) % m] += 2.0 * geo.kappa[i] * geo.dk[i][2];
    }
    return e;
  };
  double reached = 0.0;
  for (auto _ : state) {
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(n));
    std::vector<double> lo(n), hi(n), x(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) lo[i] = -lane.right_m[i], hi[i] = lane.left_m[i];
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(energy, const_cast<RaceLane*>(&lane));
    opt.set_stopval(target * 1.001);
    opt.set_maxeval(20000);
    try {
      opt.optimize(x, reached);
    } catch (const std::exception&) {
    }
  }
  state.counters["energy"] = reached;
}
BENCHMARK(BM_MinCurvatureNlopt)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
FSD_COMPARE("BM_MinCurvatureLine/0", "BM_MinCurvatureNlopt/0");
FSD_COMPARE("BM_MinCurvatureLine/1", "BM_MinCurvatureNlopt/1");

void BM_LapTimeGradientAdjoint(benchmark::State& state) {
  const Layout& l = layout(0);
  fsd::planning::DiscreteLapTime lap(l.lane, {}, 35.0, 10.0);
  const auto x = fsd::planning::min_curvature_line(l.lane, {})->offset_m;
  std::vector<double> grad;
  for (auto _ : state) benchmark::DoNotOptimize(lap(x, &grad));
}
BENCHMARK(BM_LapTimeGradientAdjoint)->Unit(benchmark::kMicrosecond);

void BM_LapTimeGradientCentralDifferences(benchmark::State& state) {
  const Layout& l = layout(0);
  fsd::planning::DiscreteLapTime lap(l.lane, {}, 35.0, 10.0);
  auto x = fsd::planning::min_curvature_line(l.lane, {})->offset_m;
  std::vector<double> grad(x.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double x0 = x[i];
      x[i] = x0 + 1e-6;
      const double fp = lap(x, nullptr);
      x[i] = x0 - 1e-6;
      grad[i] = (fp - lap(x, nullptr)) / 2e-6;
      x[i] = x0;
    }
    benchmark::DoNotOptimize(grad.data());
  }
}
BENCHMARK(BM_LapTimeGradientCentralDifferences)->Unit(benchmark::kMicrosecond);
FSD_COMPARE("BM_LapTimeGradientAdjoint", "BM_LapTimeGradientCentralDifferences");

void BM_MinTimeLine(benchmark::State& state) {
  const Layout& l = layout(static_cast<int>(state.range(0)));
  const auto start = *fsd::planning::min_curvature_line(l.lane, {});
  fsd::planning::RaceLine line;
  for (auto _ : state) line = *fsd::planning::min_time_line(l.lane, {}, {}, &start);
  state.counters["lap_s"] = line.profile.lap_s;
  state.counters["iterations"] = line.iterations;
}
BENCHMARK(BM_MinTimeLine)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

/// The same minimisation with the identity metric (plain projected L-BFGS).
void BM_MinTimeLineIdentityMetric(benchmark::State& state) {
  const Layout& l = layout(static_cast<int>(state.range(0)));
  const RaceLane& lane = l.lane;
  const auto start = *fsd::planning::min_curvature_line(lane, {});
  fsd::planning::MinTimeOptions o;
  fsd::planning::DiscreteLapTime lap(lane, {}, o.evaluation.max_speed_mps, o.curvature_rate_weight_sm3);
  const auto n = static_cast<Eigen::Index>(lane.size());
  Eigen::VectorXd lo(n), hi(n), x(n);
  for (Eigen::Index i = 0; i < n; ++i)
    lo[i] = -lane.right_m[static_cast<std::size_t>(i)], hi[i] = lane.left_m[static_cast<std::size_t>(i)];
  std::vector<double> buf, grad;
  auto f = [&](const Eigen::VectorXd& z, Eigen::VectorXd& gz) {
    buf.assign(z.data(), z.data() + z.size());
    const double t = lap(buf, &grad);
    gz = Eigen::Map<const Eigen::VectorXd>(grad.data(), z.size());
    return t;
  };
  fsd::planning::ProjectedLbfgsResult r;
  for (auto _ : state) {
    x = Eigen::Map<const Eigen::VectorXd>(start.offset_m.data(), n);
    r = fsd::planning::minimise_in_box(f, lo, hi, x, o.solver);
  }
  buf.assign(x.data(), x.data() + x.size());
  state.counters["lap_s"] = fsd::planning::evaluate_line(fsd::planning::line_points(lane, buf), true, {})->lap_s;
  state.counters["iterations"] = r.iterations;
}
BENCHMARK(BM_MinTimeLineIdentityMetric)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
FSD_COMPARE("BM_MinTimeLine/0", "BM_MinTimeLineIdentityMetric/0");
FSD_COMPARE("BM_MinTimeLine/1", "BM_MinTimeLineIdentityMetric/1");

}  // namespace

FSD_BENCHMARK_MAIN();
