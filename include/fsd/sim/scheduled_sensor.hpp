// SPDX-License-Identifier: MIT
#pragma once
// What the GNSS, IMU and GSS simulators share: construction by create(), which
// refuses invalid options naming the field, a sample schedule and a seeded random
// stream of their own.
#include <cstdint>
#include <string>
#include <utility>

#include "fsd/core/status.hpp"
#include "fsd/sim/sensor_schedule.hpp"
#include "fsd/sim/sim_random.hpp"

namespace fsd::sim {

template <typename Derived, typename OptionsT>
class ScheduledSensor {
 public:
  using Options = OptionsT;

  /// The only way to build a sensor: invalid options are an error naming the field.
  static Expected<Derived> create(Options options, std::uint64_t seed) {
    std::string why;
    if (!options.valid(&why))
      return Status(StatusCode::invalid_argument, std::string(Derived::kOptionsName) + ": " + why);
    return Derived(std::move(options), seed);
  }

  const Options& options() const noexcept { return options_; }
  const SensorSchedule& schedule() const noexcept { return schedule_; }
  PollError last_error() const noexcept { return schedule_.last_error(); }

 protected:
  /// `options` are valid (create() checked them).
  ScheduledSensor(Options options, std::uint64_t seed, std::uint64_t stream)
      : options_(std::move(options)), schedule_(options_.schedule), rng_(derive_seed(seed, stream)) {}

  Options options_;
  SensorSchedule schedule_;
  SimRandom rng_;
};

}  // namespace fsd::sim
