// SPDX-License-Identifier: MIT
// MPC solve times: the fast RTI-SQP (1 iteration, as on the car) and the NLopt reference
// on the same problems at H = 20, 40, 80, and the linearisation alone.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bench_ratio.hpp"
#include "fsd/control.hpp"

namespace {

using namespace fsd::control;

fsd::planning::CenterlineSpline oval() {
  std::vector<Eigen::Vector2d> pts;
  const double pi = std::acos(-1.0), r = 15.0, L = 60.0;
  for (double s = 0; s < L; s += 4.0) pts.emplace_back(s, -r);
  for (int i = 0; i < 12; ++i) pts.emplace_back(L + r * std::cos(-pi / 2 + pi * i / 12), r * std::sin(-pi / 2 + pi * i / 12));
  for (double s = L; s > 0; s -= 4.0) pts.emplace_back(s, r);
  for (int i = 0; i < 12; ++i) pts.emplace_back(r * std::cos(pi / 2 + pi * i / 12), r * std::sin(pi / 2 + pi * i / 12));
  return fsd::planning::CenterlineSpline::fit(pts, true).value();
}

const fsd::planning::CenterlineSpline& track() {
  static const auto s = oval();
  return s;
}

MpcMeasurement state_at(double s, double v) {
  const auto& sp = track();
  MpcMeasurement m;
  const Eigen::Vector2d p = sp.position(s);
  const double h = sp.heading(s);
  m.state << p.x(), p.y(), h, v, 0.0, v * sp.curvature(s);
  return m;
}

// Drives the measurement along the previous plan (the closed loop without a simulator),
// so each solve is warm-started by the shift as on the car.
template <typename Solver>
void run_steps(benchmark::State& st, Solver& solver, double dt) {
  MpcMeasurement m = state_at(40.0, 10.0);
  std::vector<double> times;
  for (auto _ : st) {
    const MpcSolution sol = solver.solve(m);
    benchmark::DoNotOptimize(sol.steer_cmd_rad);
    times.push_back(sol.solve_time_ms);
    const auto& x1 = solver.trajectory().x[1];
    const Eigen::Vector2d o = solver.ocp().origin();
    m.state << o.x() + x1[sX], o.y() + x1[sY], x1[sYaw], x1[sVx], x1[sVy], x1[sR];
    m.steer_rad = x1[sSteer];
    m.force_N = 1000.0 * x1[sForce];
    if (!m.state.allFinite()) m = state_at(40.0, 10.0);
  }
  (void)dt;
  std::sort(times.begin(), times.end());
  if (!times.empty()) {
    st.counters["median_ms"] = times[times.size() / 2];
    st.counters["max_ms"] = times.back();
  }
}

void BM_RtiSqp(benchmark::State& st) {
  MpcOptions o;
  o.horizon = static_cast<int>(st.range(0));
  auto s = RtiMpcSolver::create(fsd::VehicleParams{}, o, track());
  run_steps(st, *s, o.dt_s);
}

void BM_Nlopt(benchmark::State& st) {
  MpcOptions o;
  o.horizon = static_cast<int>(st.range(0));
  NloptOptions n;
  n.max_evaluations = 500;
  auto s = NloptMpcSolver::create(fsd::VehicleParams{}, o, track(), n);
  run_steps(st, *s, o.dt_s);
}

void BM_Linearise(benchmark::State& st) {
  MpcOptions o;
  o.horizon = static_cast<int>(st.range(0));
  auto s = RtiMpcSolver::create(fsd::VehicleParams{}, o, track());
  (void)s->solve(state_at(40.0, 10.0));
  for (auto _ : st) s->linearise();
}

}  // namespace

BENCHMARK(BM_Linearise)->Arg(20)->Arg(40)->Arg(80)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RtiSqp)->Arg(20)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Nlopt)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond)->Iterations(5);
// One solve at H = 80 takes ~30 s on this machine: a single iteration keeps CI short.
BENCHMARK(BM_Nlopt)->Arg(80)->Unit(benchmark::kMillisecond)->Iterations(1);
FSD_COMPARE("BM_RtiSqp/20", "BM_Nlopt/20");
FSD_COMPARE("BM_RtiSqp/40", "BM_Nlopt/40");
FSD_COMPARE("BM_RtiSqp/80", "BM_Nlopt/80");
FSD_BENCHMARK_MAIN();
