// SPDX-License-Identifier: MIT
#pragma once
// The EBS components and their failure modes (paper, table "EBS failures for unit
// testing"), fault names such as "rear.regulator:too_high", and fault sets of up to
// kMaxFaults simultaneous failures. Plain data; parsing returns Expected.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/core/status.hpp"

namespace fsd::ebs {

/// The two independent brake circuits.
enum class CircuitId : std::uint8_t { front = 0, rear = 1 };
inline constexpr int kNumCircuits = 2;

/// The parts of one circuit that can fail. The order is the order of the coverage
/// table. Connections are named by what they join:
///   tank_line     tank -> regulator inlet (the tank-side sensor port sits at its end)
///   supply_line   regulator outlet -> electric valve (the line sensor sits at its end)
///   cylinder_line electric valve -> air cylinder
enum class Part : std::uint8_t {
  tank_line = 0,
  supply_line,
  cylinder_line,
  regulator,
  electric_valve,
  manual_valve,
  tank_sensor,   ///< pneumatic sensor on the tank side of the regulator (optional, see docs)
  line_sensor,   ///< pneumatic sensor at the electric valve inlet (regulated pressure)
  brake_sensor,  ///< hydraulic brake pressure after the shuttle valve
  cylinder,      ///< air cylinder with the EBS brake master cylinder (hydraulics)
};
inline constexpr int kNumParts = 10;

/// Every modelled failure mode. Which modes apply to which part: modes_of().
enum class FaultMode : std::uint8_t {
  none = 0,
  // connections
  large_leakage,
  small_leakage,
  partially_blocked,
  blocked,
  // pressure regulator
  no_regulation,
  too_high,
  too_low,
  low_flow_rate,
  // electric (solenoid) valve
  always_open,
  always_closed,
  no_reset_to_open,
  // manual valve
  wrong_position,
  // pressure sensors: output disconnected, constant wrong output at three levels
  output_disconnected,
  constant_low,      ///< reads 0 bar
  constant_nominal,  ///< reads the value a healthy sensor shows when the EBS is ready
  constant_high,     ///< reads full scale
  // air cylinder with hydraulics
  hydraulic_leakage,
  wrong_transfer_function,
};
inline constexpr int kNumFaultModes = 19;  // including none

/// One failed component: which circuit, which part, how.
struct Fault {
  CircuitId circuit = CircuitId::front;
  Part part = Part::tank_line;
  FaultMode mode = FaultMode::none;
  friend bool operator==(const Fault&, const Fault&) = default;
};

inline constexpr std::size_t kMaxFaults = 4;

/// Up to kMaxFaults faults on distinct components (fixed size, no allocation).
class FaultSet {
 public:
  FaultSet() = default;
  /// Adds a fault. False (and unchanged) when the set is full, the fault is `none`,
  /// the mode does not apply to the part, or the component already has a fault.
  bool add(const Fault& f) noexcept;
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  const Fault& operator[](std::size_t i) const noexcept { return faults_[i]; }
  const Fault* begin() const noexcept { return faults_.data(); }
  const Fault* end() const noexcept { return faults_.data() + size_; }
  /// The failure mode of one component (`none` when it is healthy).
  FaultMode mode_of(CircuitId c, Part p) const noexcept;
  bool involves(CircuitId c, Part p) const noexcept { return mode_of(c, p) != FaultMode::none; }

 private:
  std::array<Fault, kMaxFaults> faults_{};
  std::size_t size_ = 0;
};

std::string_view to_string(CircuitId c) noexcept;
std::string_view to_string(Part p) noexcept;
std::string_view to_string(FaultMode m) noexcept;

/// The failure modes that apply to a part (empty span for an unknown value).
std::span<const FaultMode> modes_of(Part p) noexcept;
bool applies_to(Part p, FaultMode m) noexcept;
/// True for the three pneumatic/hydraulic pressure sensors.
constexpr bool is_sensor(Part p) noexcept {
  return p == Part::tank_sensor || p == Part::line_sensor || p == Part::brake_sensor;
}

/// "rear.regulator:too_high".
std::string to_string(const Fault& f);
/// "front.tank_line:blocked+rear.line_sensor:constant_low" ("nominal" when empty).
std::string to_string(const FaultSet& s);
/// "rear.regulator" (component only).
std::string component_name(CircuitId c, Part p);

/// Parses "circuit.part:mode". Errors name the bad token and list the valid values.
Expected<Fault> parse_fault(std::string_view text);
/// Parses faults joined by ',' or '+'; "nominal" or "" is the empty set.
Expected<FaultSet> parse_fault_set(std::string_view text);
/// Human-readable list of every valid "circuit.part:mode" (for error messages).
std::string valid_fault_names();

/// Every single fault over both circuits; tank-sensor faults only when it is fitted.
std::vector<Fault> all_single_faults(bool tank_sensor_fitted = true);
/// Every set of exactly k faults on k distinct components, in a fixed order
/// (lexicographic over all_single_faults()).
std::vector<FaultSet> enumerate_fault_sets(std::size_t k, bool tank_sensor_fitted = true);

}  // namespace fsd::ebs
