// SPDX-License-Identifier: MIT
// The emergency brake system of the rules: a healthy autonomous start passes the
// check-up and then brakes as required; a start with a failed front tank-pressure
// sensor is refused; every single fault is detected or proven harmless.
#include <cstdio>

#include "fsd/ebs.hpp"

namespace ebs = fsd::ebs;

int main() {
  ebs::ScenarioOptions scenario;
  scenario.drive_s = 5.0;  // simulated driving after "ready", with the monitor watching

  // 1. No fault: the check-up reaches "passed" and an EBS trigger at "ready" stops the car.
  const auto healthy = ebs::run_scenario(scenario, ebs::FaultSet{}, ebs::StartMode::autonomous);
  if (!healthy) {
    std::fprintf(stderr, "%s\n", healthy.error().message().c_str());
    return 1;
  }
  const ebs::StopResult& stop = healthy->stop_at_ready;
  std::printf("healthy start: check-up %s after %.2f s; stop from 40 km/h: %.2f m/s^2 mean, %.3f s reaction\n",
              std::string(ebs::to_string(healthy->failed_step)).c_str(), healthy->checkup_end_s,
              stop.mean_decel_mps2, stop.reaction_s);

  // 2. The front tank-pressure sensor reads 0 bar: the check-up must refuse the start.
  ebs::FaultSet faults;
  faults.add({ebs::CircuitId::front, ebs::Part::tank_sensor, ebs::FaultMode::constant_low});
  const auto faulty = ebs::run_scenario(scenario, faults, ebs::StartMode::autonomous);
  if (!faulty) return 1;
  std::printf("%s: %s (step %s, %s)\n", ebs::to_string(faults).c_str(),
              std::string(ebs::to_string(faulty->outcome)).c_str(),
              std::string(ebs::to_string(faulty->failed_step)).c_str(),
              std::string(ebs::to_string(faulty->reason)).c_str());

  // 3. Every single fault, manual and autonomous start.
  ebs::CampaignOptions campaign;
  campaign.scenario = scenario;
  campaign.max_faults = 1;
  const auto report = ebs::run_campaign(campaign);
  if (!report) return 1;
  const ebs::Coverage& c = report->by_fault_count[1];
  std::printf("single faults: %zu, detected %zu, undetected but safe %zu, undetected and unsafe %zu\n",
              c.total, c.detected(), c.undetected_safe, c.undetected_unsafe);

  // Results the example's check reads (tests/examples/run.sh).
  std::printf("result healthy_checkup_passed %d\n", healthy->failed_step == ebs::CheckupStep::passed ? 1 : 0);
  std::printf("result healthy_stop_decel_mps2 %.3f\n", stop.mean_decel_mps2);
  std::printf("result healthy_stop_reaction_s %.3f\n", stop.reaction_s);
  std::printf("result faulty_detected %d\n", ebs::is_detected(faulty->outcome) ? 1 : 0);
  std::printf("result campaign_faults %zu\n", c.total);
  std::printf("result campaign_unsafe %zu\n", c.undetected_unsafe);
  return 0;
}
