// SPDX-License-Identifier: MIT
#pragma once
// The outcome of one EKF measurement update.
#include <cstdint>
#include <string_view>

namespace fsd::estimation {

/// What happened to a measurement.
enum class UpdateStatus : std::uint8_t {
  accepted = 0,          ///< fused into the state
  rejected_gate,         ///< NIS above the chi-square gate: an outlier
  rejected_invalid,      ///< NaN/Inf value or covariance, bad timestamp, unknown sensor, singular S
  rejected_stale,        ///< older than the out-of-sequence horizon
  rejected_unhealthy,    ///< the sensor's health monitor rejected it (stuck value, heading jump)
  rejected_uninitialized,///< the filter has no state yet (waiting for a GNSS fix or a pose)
  buffered,              ///< a control input (steering) that was stored, not fused
};

constexpr std::string_view to_string(UpdateStatus s) noexcept {
  switch (s) {
    case UpdateStatus::accepted: return "accepted";
    case UpdateStatus::rejected_gate: return "rejected_gate";
    case UpdateStatus::rejected_invalid: return "rejected_invalid";
    case UpdateStatus::rejected_stale: return "rejected_stale";
    case UpdateStatus::rejected_unhealthy: return "rejected_unhealthy";
    case UpdateStatus::rejected_uninitialized: return "rejected_uninitialized";
    case UpdateStatus::buffered: return "buffered";
  }
  return "unknown_update_status";
}

/// Result of an update. `reason` is a static string (no allocation) that says
/// what was wrong when the measurement was not accepted, empty otherwise.
template <typename T>
struct UpdateResult {
  UpdateStatus status = UpdateStatus::rejected_invalid;
  T nis = T(0);             ///< normalised innovation squared y' S^-1 y (0 when not computed)
  int dof = 0;              ///< measurement dimension
  T gate = T(0);            ///< the chi-square threshold NIS was compared with
  const char* reason = "";  ///< why it was not accepted
  int replayed = 0;         ///< later measurements re-processed (out-of-sequence arrival)

  bool accepted() const noexcept { return status == UpdateStatus::accepted; }
};

}  // namespace fsd::estimation
