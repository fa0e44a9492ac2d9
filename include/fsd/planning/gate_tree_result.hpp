// SPDX-License-Identifier: MIT
#pragma once
// What a gate-tree search returns: the outcome, the path (start pose first) and its cost
// and length.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "fsd/core/status.hpp"

namespace fsd::planning {

enum class SearchOutcome : unsigned char {
  closed_loop,        ///< reached the start again: a full lap
  end_of_gates,       ///< no gate left ahead (normal end of a local view or open track)
  max_gates,          ///< stopped at max_path_gates
  too_short,          ///< fewer than min_path_gates gates found
  no_gate_found,      ///< no gate ahead of the start pose at all
  invalid_input,      ///< non-finite cone or pose
  capacity_exceeded,  ///< more cones or gates than reserved
  one_boundary,       ///< no gate path: the path follows the one visible boundary
};

constexpr std::string_view to_string(SearchOutcome o) noexcept {
  switch (o) {
    case SearchOutcome::closed_loop: return "closed_loop";
    case SearchOutcome::end_of_gates: return "end_of_gates";
    case SearchOutcome::max_gates: return "max_gates";
    case SearchOutcome::too_short: return "too_short";
    case SearchOutcome::no_gate_found: return "no_gate_found";
    case SearchOutcome::invalid_input: return "invalid_input";
    case SearchOutcome::capacity_exceeded: return "capacity_exceeded";
    case SearchOutcome::one_boundary: return "one_boundary";
  }
  return "invalid";
}

inline constexpr std::int32_t kStartPoint = -1;        ///< PathPoint::gate of the start pose
inline constexpr std::int32_t kOneBoundaryPoint = -2;  ///< PathPoint::gate of a one-boundary point

struct PathPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::int32_t gate = -1;  ///< index into gates(); kStartPoint or kOneBoundaryPoint otherwise
  double cost = 0.0;       ///< cost of reaching this gate
};

struct SearchResult {
  SearchOutcome outcome = SearchOutcome::no_gate_found;
  const char* message = "";            ///< why the search stopped (static text)
  std::span<const PathPoint> path;     ///< start pose first; points into the planner: valid until its next search, and only while it lives
  double total_cost = 0.0;
  double length_m = 0.0;               ///< polyline length of path
  std::size_t bad_index = static_cast<std::size_t>(-1);  ///< offending cone, if any
  std::size_t gate_count() const noexcept { return path.empty() ? 0 : path.size() - 1; }
  /// A usable path: a gate path, or a one-boundary path (check `outcome` to tell them apart).
  bool ok() const noexcept {
    return outcome == SearchOutcome::closed_loop || outcome == SearchOutcome::end_of_gates ||
           outcome == SearchOutcome::max_gates || outcome == SearchOutcome::one_boundary;
  }
  bool closed() const noexcept { return outcome == SearchOutcome::closed_loop; }
  /// A Status for callers outside the hot path (allocates the message).
  Status status() const {
    if (ok()) return Status::ok_status();
    const StatusCode c = outcome == SearchOutcome::invalid_input ? StatusCode::invalid_argument
                         : outcome == SearchOutcome::capacity_exceeded ? StatusCode::out_of_range
                                                                       : StatusCode::not_found;
    return Status(c, std::string(to_string(outcome)) + ": " + message);
  }
};

}  // namespace fsd::planning
