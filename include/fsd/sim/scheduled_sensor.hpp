#pragma once
// What the GNSS, IMU and GSS simulators share: options validated at
// construction (invalid options give a sensor that never fires, status() says
// why), a sample schedule and a seeded random stream of their own.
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

  /// Like the constructor, but invalid options are an error instead of a dead sensor.
  static Expected<Derived> create(Options options, std::uint64_t seed) {
    Derived s(std::move(options), seed);
    if (!s.status().ok()) return s.status();
    return s;
  }

  const Options& options() const noexcept { return options_; }
  const SensorSchedule& schedule() const noexcept { return schedule_; }
  const Status& status() const noexcept { return status_; }
  PollError last_error() const noexcept { return schedule_.last_error(); }

 protected:
  ScheduledSensor(Options options, std::uint64_t seed, std::uint64_t stream, const char* options_name)
      : options_(std::move(options)), schedule_(options_.schedule), rng_(derive_seed(seed, stream)) {
    std::string why;
    if (!options_.valid(&why)) {
      status_ = Status(StatusCode::invalid_argument, std::string(options_name) + ": " + why);
      schedule_.disable();
    }
  }

  Options options_;
  SensorSchedule schedule_;
  SimRandom rng_;
  Status status_{};
};

}  // namespace fsd::sim
