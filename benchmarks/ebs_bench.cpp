// SPDX-License-Identifier: MIT
// EBS benchmarks.
//  * One simulated autonomous check-up: our specialised circuit vs a naive generic
//    netlist integrator (element list, per-step current vector) driving the same
//    CheckupSequence; the speed-up is printed at the end (FSD_COMPARE).
//  * Fault campaigns: singles and doubles, and a 1-in-25 sample of the triples whose
//    time is extrapolated to the full triple campaign ("full_triple_s"), each in
//    parallel and beside the single-threaded baseline ("speedup").
//    The full triple campaign runs when FSD_EBS_FULL_CAMPAIGN=1 is set.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <cstdlib>
#include <vector>

#include "bench_ratio.hpp"
#include "fsd/ebs.hpp"

namespace {
using namespace fsd::ebs;

// --- naive baseline: a generic netlist of linear resistors, capacitors and the two
// nonlinear two-ports, integrated with forward Euler the textbook way.
struct NaiveNetlist {
  enum class Kind { resistor, to_ground, regulator, relief, valve_path, exhaust_path, vent };
  struct Element {
    Kind kind;
    int a, b;
    double value;
  };
  // nodes per circuit: 0 T, 1 I, 2 O, 3 S, 4 C ; hydraulic state separately
  std::vector<Element> elements;
  std::vector<double> cap, p;
  std::vector<double> hyd;
  CircuitParams cp{};
  NaiveNetlist() {
    for (int c = 0; c < kNumCircuits; ++c) {
      const int o = 5 * c;
      for (double v : {cp.tank_volume_L, cp.inlet_volume_L, cp.outlet_volume_L, cp.supply_volume_L,
                       cp.cylinder_volume_L})
        cap.push_back(v);
      for (int i = 0; i < 5; ++i) p.push_back(i == 0 ? cp.fill_pressure_bar : 0.0);
      elements.push_back({Kind::resistor, o + 0, o + 1, cp.tank_line_R});
      elements.push_back({Kind::regulator, o + 1, o + 2, cp.regulator_R});
      elements.push_back({Kind::relief, o + 1, o + 2, cp.regulator_relief_R});
      elements.push_back({Kind::resistor, o + 2, o + 3, cp.supply_line_R});
      elements.push_back({Kind::valve_path, o + 3, o + 4, cp.valve_R + cp.cylinder_line_R});
      elements.push_back({Kind::exhaust_path, o + 4, -1, cp.exhaust_R + cp.cylinder_line_R});
      hyd.push_back(0.0);
    }
  }
  void step(const ValveCommands& cmd, double dt) {
    std::vector<double> current(p.size(), 0.0);  // allocated every step, like a naive solver
    for (const Element& e : elements) {
      const int circuit = e.a / 5;
      const bool open = !cmd.energised[static_cast<std::size_t>(circuit)];
      double q = 0.0;
      int from = e.a, to = e.b;
      switch (e.kind) {
        case Kind::resistor: q = (p[e.a] - p[e.b]) / e.value; break;
        case Kind::regulator: {
          const double target = std::min(p[e.a], cp.regulator_set_bar);
          q = target > p[e.b] ? (target - p[e.b]) / e.value : 0.0;
          break;
        }
        case Kind::relief: {
          const double target = std::min(p[e.a], cp.regulator_set_bar);
          q = p[e.b] > target ? (p[e.b] - target) / e.value : 0.0;
          from = e.b;
          to = -1;
          break;
        }
        case Kind::valve_path: q = open ? (p[e.a] - p[e.b]) / e.value : 0.0; break;
        case Kind::exhaust_path: q = open ? 0.0 : p[e.a] / e.value; break;
        case Kind::to_ground:
        case Kind::vent: q = p[e.a] / e.value; break;
      }
      current[static_cast<std::size_t>(from)] -= q;
      if (to >= 0) current[static_cast<std::size_t>(to)] += q;
    }
    for (std::size_t i = 0; i < p.size(); ++i) p[i] += dt * current[i] / cap[i];
    for (std::size_t c = 0; c < hyd.size(); ++c) {
      const double target = cp.hydraulic_gain * std::max(0.0, p[5 * c + 4] - cp.cylinder_preload_bar);
      hyd[c] += dt * (target - hyd[c]) / cp.hydraulic_time_constant_s;
    }
  }
  SensorVoltages sensors(const EbsParams& ep) const {
    SensorVoltages v{};
    for (std::size_t c = 0; c < kNumCircuits; ++c) {
      v[c].tank_V = ep.tank_sensor.to_volts(p[5 * c + 1]);
      v[c].line_V = ep.line_sensor.to_volts(p[5 * c + 3]);
      v[c].brake_V = ep.brake_sensor.to_volts(hyd[c]);
    }
    return v;
  }
};

double naive_checkup() {
  NaiveNetlist net;
  auto seq = *CheckupSequence::create({}, StartMode::autonomous);
  const EbsParams ep{};
  CheckupOutput out;
  double t = 0;
  for (int k = 0; k < 100000 && !out.done(); ++k) {
    out = seq.step(t, net.sensors(ep));
    for (int i = 0; i < 4; ++i) net.step(out.valves, 0.00025);
    t += 0.001;
  }
  return out.passed() ? t : -t;
}

double our_checkup() {
  ScenarioOptions o;
  o.drive_s = 0.0;
  o.sensor_noise = false;
  auto plant = *EbsCircuit::create(o.plant, {}, ManualValve::closed_for_autonomous);
  auto seq = *CheckupSequence::create(o.checkup, StartMode::autonomous);
  CheckupOutput out;
  double t = 0;
  for (int k = 0; k < 100000 && !out.done(); ++k) {
    out = seq.step(t, plant.read_sensors(false));
    for (int i = 0; i < 4; ++i) plant.step(out.valves, 0.00025);
    t += 0.001;
  }
  return out.passed() ? t : -t;
}

void BM_Checkup(benchmark::State& state) {
  double end = 0;
  for (auto _ : state) benchmark::DoNotOptimize(end = our_checkup());
  state.counters["passed_at_s"] = end;  // > 0: the check-up passed, at this sim time
}
BENCHMARK(BM_Checkup)->Unit(benchmark::kMillisecond);

void BM_NaiveCheckup(benchmark::State& state) {
  double end = 0;
  for (auto _ : state) benchmark::DoNotOptimize(end = naive_checkup());
  state.counters["passed_at_s"] = end;
}
BENCHMARK(BM_NaiveCheckup)->Unit(benchmark::kMillisecond);
FSD_COMPARE("BM_Checkup", "BM_NaiveCheckup");

void BM_ScenarioWithDrive(benchmark::State& state) {  // full autonomous start, 30 s drive
  for (auto _ : state) benchmark::DoNotOptimize(run_scenario({}, {}, StartMode::autonomous));
}
BENCHMARK(BM_ScenarioWithDrive)->Unit(benchmark::kMillisecond);

std::vector<FaultSet> sample(std::size_t k, std::size_t every) {
  std::vector<FaultSet> all = enumerate_fault_sets(k), out;
  for (std::size_t i = 0; i < all.size(); i += every) out.push_back(all[i]);
  return out;
}

double campaign_seconds(const std::vector<FaultSet>& sets, unsigned threads) {
  CampaignOptions o;
  o.threads = threads;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run_fault_sets(o, sets);
  benchmark::DoNotOptimize(r);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// range(0) = fault count, range(1) = sampling stride over the enumerated sets.
void BM_Campaign(benchmark::State& state) {
  const auto k = static_cast<std::size_t>(state.range(0));
  const auto every = static_cast<std::size_t>(state.range(1));
  const auto sets = sample(k, every);
  const std::size_t full = enumerate_fault_sets(k).size();
  double parallel = 0;
  for (auto _ : state) {
    parallel = campaign_seconds(sets, 0);
    state.SetIterationTime(parallel);
  }
  const double serial = campaign_seconds(sets, 1);
  state.counters["sets"] = static_cast<double>(sets.size());
  state.counters["serial_s"] = serial;
  state.counters["speedup"] = serial / parallel;
  state.counters["full_campaign_s"] = parallel * static_cast<double>(full) / static_cast<double>(sets.size());
}
BENCHMARK(BM_Campaign)->Args({1, 1})->Args({2, 1})->Args({3, 25})->UseManualTime()
    ->Iterations(1)->Unit(benchmark::kSecond);

void BM_FullTripleCampaign(benchmark::State& state) {
  const auto sets = enumerate_fault_sets(3);
  for (auto _ : state) state.SetIterationTime(campaign_seconds(sets, 0));
  state.counters["sets"] = static_cast<double>(sets.size());
}

}  // namespace

int main(int argc, char** argv) {
  const char* full = std::getenv("FSD_EBS_FULL_CAMPAIGN");
  if (full && std::string(full) == "1")
    benchmark::RegisterBenchmark("BM_FullTripleCampaign", BM_FullTripleCampaign)
        ->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
  return fsd::bench::run_with_ratios(argc, argv);
}
