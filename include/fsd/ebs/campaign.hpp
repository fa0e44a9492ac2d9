// SPDX-License-Identifier: MIT
#pragma once
// Exhaustive fault-injection campaign: every set of 1..max_faults failure modes on
// distinct components, each run as a manual and an autonomous start, in parallel.
#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/ebs/scenario.hpp"

namespace fsd::ebs {

struct CampaignOptions {
  ScenarioOptions scenario{};
  std::size_t max_faults = 3;  ///< 1..kMaxFaults
  unsigned threads = 0;        ///< 0 = std::thread::hardware_concurrency()
  bool run_manual = true;      ///< also run every fault set as a manual start
  bool valid(std::string* why = nullptr) const;
};

struct CombinationResult {
  FaultSet faults{};
  Outcome overall = Outcome::undetected_safe;  ///< see combine()
  Outcome autonomous = Outcome::undetected_safe;
  Outcome manual = Outcome::undetected_safe;
  CheckupStep autonomous_step = CheckupStep::passed;
  FailureReason autonomous_reason = FailureReason::none;
  CheckupStep manual_step = CheckupStep::passed;
  FailureReason manual_reason = FailureReason::none;
  double detect_time_s = 0;
  double stop_mean_decel_mps2 = 0;  ///< worst of the autonomous truth stops
  double stop_reaction_s = 0;       ///< worst of the autonomous truth stops
  double manual_max_ebs_bar = 0;
};

/// Overall class of a fault set: unsafe if either start is unsafe; otherwise the
/// autonomous outcome, upgraded to detected_checkup when only the manual check saw it.
Outcome combine(Outcome autonomous, Outcome manual, bool manual_run) noexcept;

struct Coverage {
  std::size_t total = 0, detected_checkup = 0, detected_driving = 0, undetected_safe = 0,
              undetected_unsafe = 0;
  void add(Outcome o) noexcept;
  std::size_t detected() const noexcept { return detected_checkup + detected_driving; }
  /// Fraction detected or proven safe (1 when empty).
  double covered_fraction() const noexcept {
    return total ? static_cast<double>(total - undetected_unsafe) / static_cast<double>(total) : 1.0;
  }
};

struct CampaignReport {
  std::vector<CombinationResult> results;
  std::array<Coverage, kMaxFaults + 1> by_fault_count{};
  /// [fault count][circuit][part]: fault sets of that size involving the component.
  std::array<std::array<std::array<Coverage, kNumParts>, kNumCircuits>, kMaxFaults + 1>
      by_component{};
  /// [fault count][step]: autonomous check-up detections per step (vent_check = manual).
  std::array<std::array<std::size_t, kNumCheckupSteps>, kMaxFaults + 1> detected_in_step{};
  void add(const CombinationResult& r);
};

/// Runs the given fault sets (scenario seed = options.scenario.seed + index).
/// progress(done, total) is called from worker threads (may be empty).
Expected<CampaignReport> run_fault_sets(
    const CampaignOptions& options, const std::vector<FaultSet>& sets,
    const std::function<void(std::size_t, std::size_t)>& progress = {});
/// All fault sets of 1..max_faults faults.
Expected<CampaignReport> run_campaign(
    const CampaignOptions& options,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace fsd::ebs
