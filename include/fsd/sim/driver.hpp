// SPDX-License-Identifier: MIT
#pragma once
// What the closed-loop runner hands a driver every control period, and the
// Driver concept (oracle, MPC on truth, or the full autonomous system).
#include <concepts>

#include "fsd/sim/actuators.hpp"
#include "fsd/sim/sensor_suite.hpp"
#include "fsd/sim/truth.hpp"

namespace fsd::sim {

struct DriverInput {
  double t_s = 0.0;
  /// Ground truth. Only the oracle may look at it; a real stack uses sensors.
  TruthSample truth{};
  /// Sensor readings that arrived since the previous control step (null when
  /// sensors are not simulated).
  const SensorFrame* sensors = nullptr;
};

template <typename D>
concept Driver = requires(D d, const DriverInput& in) {
  { d.step(in) } -> std::same_as<VehicleCommand>;
  d.request_stop();  // the run is over: brake to a standstill
};

}  // namespace fsd::sim
