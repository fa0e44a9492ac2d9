// SPDX-License-Identifier: MIT
#include "fsd/ebs/campaign.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

namespace fsd::ebs {

bool CampaignOptions::valid(std::string* why) const {
  if (!scenario.valid(why)) return false;
  if (max_faults < 1 || max_faults > kMaxFaults) {
    if (why) *why = "max_faults must be in [1, " + std::to_string(kMaxFaults) + "]";
    return false;
  }
  if (threads > 1024) {
    if (why) *why = "threads must be <= 1024 (0 = all cores)";
    return false;
  }
  return true;
}

Outcome combine(Outcome autonomous, Outcome manual, bool manual_run) noexcept {
  if (autonomous == Outcome::undetected_unsafe) return autonomous;
  if (manual_run && manual == Outcome::undetected_unsafe) return manual;
  if (manual_run && autonomous == Outcome::undetected_safe && is_detected(manual))
    return Outcome::detected_checkup;
  return autonomous;
}

void Coverage::add(Outcome o) noexcept {
  ++total;
  switch (o) {
    case Outcome::detected_checkup: ++detected_checkup; break;
    case Outcome::detected_driving: ++detected_driving; break;
    case Outcome::undetected_safe: ++undetected_safe; break;
    case Outcome::undetected_unsafe: ++undetected_unsafe; break;
  }
}

void CampaignReport::add(const CombinationResult& r) {
  const std::size_t k = std::min(r.faults.size(), kMaxFaults);
  by_fault_count[k].add(r.overall);
  for (std::size_t c = 0; c < kNumCircuits; ++c)
    for (int p = 0; p < kNumParts; ++p)
      if (r.faults.involves(static_cast<CircuitId>(c), static_cast<Part>(p)))
        by_component[k][c][static_cast<std::size_t>(p)].add(r.overall);
  if (r.autonomous == Outcome::detected_checkup)
    ++detected_in_step[k][static_cast<std::size_t>(r.autonomous_step)];
  else if (r.manual == Outcome::detected_checkup)
    ++detected_in_step[k][static_cast<std::size_t>(r.manual_step)];
}

Expected<CampaignReport> run_fault_sets(
    const CampaignOptions& options, const std::vector<FaultSet>& sets,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  std::string why;
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "CampaignOptions: " + why);
  for (const FaultSet& s : sets)
    for (const Fault& f : s)
      if (f.part == Part::tank_sensor && !options.scenario.plant.tank_sensor_fitted)
        return Status(StatusCode::invalid_argument,
                      "fault " + to_string(f) + " on a tank sensor that is not fitted");

  CampaignReport report;
  report.results.resize(sets.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex err_mu;
  Status first_error;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= sets.size()) return;
      ScenarioOptions so = options.scenario;
      so.seed = options.scenario.seed + i;
      so.trace_period_s = 0.0;
      CombinationResult r;
      r.faults = sets[i];
      auto a = run_scenario(so, sets[i], StartMode::autonomous);
      if (!a) {
        std::lock_guard<std::mutex> lock(err_mu);
        if (first_error.ok()) first_error = a.error();
        return;
      }
      r.autonomous = a->outcome;
      r.autonomous_step = a->failed_step;
      r.autonomous_reason = a->reason;
      r.detect_time_s = a->detect_time_s;
      if (a->outcome != Outcome::detected_checkup) {
        const bool ready_worse =
            a->stop_at_ready.mean_decel_mps2 < a->stop_at_end.mean_decel_mps2;
        r.stop_mean_decel_mps2 = ready_worse ? a->stop_at_ready.mean_decel_mps2
                                             : a->stop_at_end.mean_decel_mps2;
        r.stop_reaction_s = std::max(a->stop_at_ready.reaction_s, a->stop_at_end.reaction_s);
      }
      if (options.run_manual) {
        auto m = run_scenario(so, sets[i], StartMode::manual);
        if (!m) {
          std::lock_guard<std::mutex> lock(err_mu);
          if (first_error.ok()) first_error = m.error();
          return;
        }
        r.manual = m->outcome;
        r.manual_step = m->failed_step;
        r.manual_reason = m->reason;
        r.manual_max_ebs_bar = m->manual_max_ebs_bar;
      }
      r.overall = combine(r.autonomous, r.manual, options.run_manual);
      report.results[i] = r;
      const std::size_t d = done.fetch_add(1) + 1;
      if (progress) progress(d, sets.size());
    }
  };
  unsigned n = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  n = static_cast<unsigned>(std::min<std::size_t>(n, std::max<std::size_t>(1, sets.size())));
  std::vector<std::thread> pool;
  pool.reserve(n > 0 ? n - 1 : 0);
  for (unsigned i = 1; i < n; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (!first_error.ok()) return first_error;
  for (const CombinationResult& r : report.results) report.add(r);
  return report;
}

Expected<CampaignReport> run_campaign(const CampaignOptions& options,
                                      const std::function<void(std::size_t, std::size_t)>& progress) {
  std::string why;
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "CampaignOptions: " + why);
  std::vector<FaultSet> sets;
  for (std::size_t k = 1; k <= options.max_faults; ++k) {
    auto s = enumerate_fault_sets(k, options.scenario.plant.tank_sensor_fitted);
    sets.insert(sets.end(), s.begin(), s.end());
  }
  return run_fault_sets(options, sets, progress);
}

}  // namespace fsd::ebs
