// SPDX-License-Identifier: MIT
#pragma once
// Per-sensor health as seen by the vehicle EKF, and the fallback modes it selects.
#include <cstdint>
#include <limits>
#include <string_view>

#include "fsd/estimation/update_result.hpp"

namespace fsd::estimation {

/// Which sensors the filter currently relies on (paper, "State Estimation").
enum class FallbackMode : std::uint8_t {
  all_sensors = 0,    ///< GNSS + IMU + GSS, rigid-body model
  gnss_lost,          ///< IMU + GSS: v and r observable, X, Y, psi drift
  gss_lost,           ///< GNSS + IMU: small loss in v_y accuracy
  gnss_and_gss_lost,  ///< IMU only, kinematic bicycle process model (steering input)
};
inline constexpr int kFallbackModeCount = 4;

constexpr std::string_view to_string(FallbackMode m) noexcept {
  switch (m) {
    case FallbackMode::all_sensors: return "all_sensors";
    case FallbackMode::gnss_lost: return "gnss_lost";
    case FallbackMode::gss_lost: return "gss_lost";
    case FallbackMode::gnss_and_gss_lost: return "gnss_and_gss_lost";
  }
  return "unknown_mode";
}

/// Health of one sensor stream. "Available" means a sample was accepted within
/// the sensor's timeout; rejected samples (gate, invalid, unhealthy) do not
/// keep a sensor available.
struct SensorHealth {
  bool available = false;     ///< accepted a sample within the timeout
  bool stuck = false;         ///< GSS: value frozen while the IMU integrates a speed change
  bool heading_jump = false;  ///< GNSS heading: last sample jumped against the yaw rate
  bool last_invalid = false;  ///< last sample had NaN/Inf in a value or covariance
  double last_accepted_t_s = -std::numeric_limits<double>::infinity();
  std::uint32_t accepted = 0;
  std::uint32_t rejected_gate = 0;
  std::uint32_t rejected_invalid = 0;
  std::uint32_t rejected_unhealthy = 0;
  std::uint32_t rejected_stale = 0;
};

/// Counts one sample's outcome at time t_s in its sensor's health: an accepted (or
/// buffered) sample keeps the sensor available, any rejection does not.
inline void record_update(SensorHealth& h, UpdateStatus status, double t_s) noexcept {
  h.last_invalid = false;
  switch (status) {
    case UpdateStatus::accepted:
    case UpdateStatus::buffered:
      ++h.accepted;
      h.last_accepted_t_s = t_s;
      break;
    case UpdateStatus::rejected_gate: ++h.rejected_gate; break;
    case UpdateStatus::rejected_invalid:
      ++h.rejected_invalid;
      h.last_invalid = true;
      break;
    case UpdateStatus::rejected_unhealthy: ++h.rejected_unhealthy; break;
    case UpdateStatus::rejected_stale: ++h.rejected_stale; break;
    case UpdateStatus::rejected_uninitialized: break;
  }
}

}  // namespace fsd::estimation
