// SPDX-License-Identifier: MIT
#pragma once
// Google Benchmark main that also prints, for registered (ours, baseline) pairs,
// how many times faster ours was in the same run:
//   FSD_COMPARE("BM_Ours/8", "BM_Naive/8");
//   FSD_BENCHMARK_MAIN();
#include <benchmark/benchmark.h>

#include <cstdio>
#include <unistd.h>
#include <map>
#include <set>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace fsd::bench {

inline std::vector<std::pair<std::string, std::string>>& comparisons() {
  static std::vector<std::pair<std::string, std::string>> c;
  return c;
}

inline bool compare(std::string ours, std::string baseline) {
  comparisons().emplace_back(std::move(ours), std::move(baseline));
  return true;
}

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  // Colour only on a terminal, so CI logs and docs stay readable.
  RatioReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_Defaults : OO_None) {}

  // Keyed by "function/args", so FSD_COMPARE names stay valid with ->Iterations(n)
  // (which adds "/iterations:n") and with --benchmark_repetitions (the median is used).
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      std::string key = r.run_name.function_name;
      if (!r.run_name.args.empty()) key += "/" + r.run_name.args;
      const double ns = r.GetAdjustedCPUTime() * to_ns(r.time_unit);
      if (r.run_type == Run::RT_Iteration && !median_.count(key)) cpu_ns_[key] = ns;
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        cpu_ns_[key] = ns;
        median_.insert(key);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (comparisons().empty()) return;
    std::ostream& out = GetOutputStream();
    char line[200];
    std::snprintf(line, sizeof line, "\n%-44s %-44s %10s\n", "ours", "baseline", "speed-up");
    out << line;
    for (const auto& [ours, base] : comparisons()) {
      const auto a = cpu_ns_.find(ours), b = cpu_ns_.find(base);
      if (a == cpu_ns_.end() || b == cpu_ns_.end()) continue;  // filtered out
      std::snprintf(line, sizeof line, "%-44s %-44s %9.2fx\n", ours.c_str(), base.c_str(),
                    b->second / a->second);
      out << line;
    }
    out.flush();
  }

 private:
  static double to_ns(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond: return 1.0;
      case benchmark::kMicrosecond: return 1e3;
      case benchmark::kMillisecond: return 1e6;
      case benchmark::kSecond: return 1e9;
    }
    return 1.0;
  }
  std::map<std::string, double> cpu_ns_;
  std::set<std::string> median_;  // keys whose median aggregate has been seen
};

inline int run_with_ratios(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace fsd::bench

#define FSD_BENCH_CONCAT2(a, b) a##b
#define FSD_BENCH_CONCAT(a, b) FSD_BENCH_CONCAT2(a, b)
#define FSD_COMPARE(ours, baseline) \
  static const bool FSD_BENCH_CONCAT(fsd_compare_, __LINE__) = ::fsd::bench::compare(ours, baseline)
#define FSD_BENCHMARK_MAIN() \
  int main(int argc, char** argv) { return ::fsd::bench::run_with_ratios(argc, argv); }
