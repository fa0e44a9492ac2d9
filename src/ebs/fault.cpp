// SPDX-License-Identifier: MIT
#include "fsd/ebs/fault.hpp"

#include <algorithm>

namespace fsd::ebs {
namespace {

constexpr std::array<FaultMode, 4> kConnectionModes{
    FaultMode::large_leakage, FaultMode::small_leakage, FaultMode::partially_blocked,
    FaultMode::blocked};
constexpr std::array<FaultMode, 4> kRegulatorModes{FaultMode::no_regulation, FaultMode::too_high,
                                                   FaultMode::too_low, FaultMode::low_flow_rate};
constexpr std::array<FaultMode, 3> kValveModes{FaultMode::always_open, FaultMode::always_closed,
                                               FaultMode::no_reset_to_open};
constexpr std::array<FaultMode, 1> kManualValveModes{FaultMode::wrong_position};
constexpr std::array<FaultMode, 4> kSensorModes{FaultMode::output_disconnected,
                                                FaultMode::constant_low,
                                                FaultMode::constant_nominal,
                                                FaultMode::constant_high};
constexpr std::array<FaultMode, 2> kCylinderModes{FaultMode::hydraulic_leakage,
                                                  FaultMode::wrong_transfer_function};

constexpr std::array<CircuitId, kNumCircuits> kCircuits{CircuitId::front, CircuitId::rear};

bool known(CircuitId c) { return c == CircuitId::front || c == CircuitId::rear; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string_view to_string(CircuitId c) noexcept {
  switch (c) {
    case CircuitId::front: return "front";
    case CircuitId::rear: return "rear";
  }
  return "unknown_circuit";
}

std::string_view to_string(Part p) noexcept {
  switch (p) {
    case Part::tank_line: return "tank_line";
    case Part::supply_line: return "supply_line";
    case Part::cylinder_line: return "cylinder_line";
    case Part::regulator: return "regulator";
    case Part::electric_valve: return "electric_valve";
    case Part::manual_valve: return "manual_valve";
    case Part::tank_sensor: return "tank_sensor";
    case Part::line_sensor: return "line_sensor";
    case Part::brake_sensor: return "brake_sensor";
    case Part::cylinder: return "cylinder";
  }
  return "unknown_part";
}

std::string_view to_string(FaultMode m) noexcept {
  switch (m) {
    case FaultMode::none: return "none";
    case FaultMode::large_leakage: return "large_leakage";
    case FaultMode::small_leakage: return "small_leakage";
    case FaultMode::partially_blocked: return "partially_blocked";
    case FaultMode::blocked: return "blocked";
    case FaultMode::no_regulation: return "no_regulation";
    case FaultMode::too_high: return "too_high";
    case FaultMode::too_low: return "too_low";
    case FaultMode::low_flow_rate: return "low_flow_rate";
    case FaultMode::always_open: return "always_open";
    case FaultMode::always_closed: return "always_closed";
    case FaultMode::no_reset_to_open: return "no_reset_to_open";
    case FaultMode::wrong_position: return "wrong_position";
    case FaultMode::output_disconnected: return "output_disconnected";
    case FaultMode::constant_low: return "constant_low";
    case FaultMode::constant_nominal: return "constant_nominal";
    case FaultMode::constant_high: return "constant_high";
    case FaultMode::hydraulic_leakage: return "hydraulic_leakage";
    case FaultMode::wrong_transfer_function: return "wrong_transfer_function";
  }
  return "unknown_fault_mode";
}

std::span<const FaultMode> modes_of(Part p) noexcept {
  switch (p) {
    case Part::tank_line:
    case Part::supply_line:
    case Part::cylinder_line: return kConnectionModes;
    case Part::regulator: return kRegulatorModes;
    case Part::electric_valve: return kValveModes;
    case Part::manual_valve: return kManualValveModes;
    case Part::tank_sensor:
    case Part::line_sensor:
    case Part::brake_sensor: return kSensorModes;
    case Part::cylinder: return kCylinderModes;
  }
  return {};
}

bool applies_to(Part p, FaultMode m) noexcept {
  const auto modes = modes_of(p);
  return std::find(modes.begin(), modes.end(), m) != modes.end();
}

bool FaultSet::add(const Fault& f) noexcept {
  if (size_ >= kMaxFaults || f.mode == FaultMode::none || !known(f.circuit) ||
      !applies_to(f.part, f.mode) || involves(f.circuit, f.part))
    return false;
  faults_[size_++] = f;
  return true;
}

FaultMode FaultSet::mode_of(CircuitId c, Part p) const noexcept {
  for (std::size_t i = 0; i < size_; ++i)
    if (faults_[i].circuit == c && faults_[i].part == p) return faults_[i].mode;
  return FaultMode::none;
}

std::string component_name(CircuitId c, Part p) {
  std::string s(to_string(c));
  s += '.';
  s += to_string(p);
  return s;
}

std::string to_string(const Fault& f) {
  std::string s = component_name(f.circuit, f.part);
  s += ':';
  s += to_string(f.mode);
  return s;
}

std::string to_string(const FaultSet& set) {
  if (set.empty()) return "nominal";
  std::string s;
  for (const Fault& f : set) {
    if (!s.empty()) s += '+';
    s += to_string(f);
  }
  return s;
}

std::string valid_fault_names() {
  std::string s = "circuits: front, rear; parts and their modes:";
  for (int p = 0; p < kNumParts; ++p) {
    const auto part = static_cast<Part>(p);
    s += "\n  ";
    s += to_string(part);
    s += ": ";
    bool first = true;
    for (FaultMode m : modes_of(part)) {
      if (!first) s += ", ";
      first = false;
      s += to_string(m);
    }
  }
  return s;
}

Expected<Fault> parse_fault(std::string_view text) {
  const std::string_view t = trim(text);
  const auto dot = t.find('.');
  const auto colon = t.find(':');
  if (dot == std::string_view::npos || colon == std::string_view::npos || colon < dot)
    return Status(StatusCode::invalid_argument,
                  "fault '" + std::string(t) + "' is not of the form circuit.part:mode; " +
                      valid_fault_names());
  const std::string_view cname = t.substr(0, dot);
  const std::string_view pname = t.substr(dot + 1, colon - dot - 1);
  const std::string_view mname = t.substr(colon + 1);
  Fault f;
  bool found = false;
  for (CircuitId c : kCircuits)
    if (to_string(c) == cname) {
      f.circuit = c;
      found = true;
    }
  if (!found)
    return Status(StatusCode::invalid_argument,
                  "unknown circuit '" + std::string(cname) + "' (valid: front, rear)");
  found = false;
  for (int p = 0; p < kNumParts; ++p)
    if (to_string(static_cast<Part>(p)) == pname) {
      f.part = static_cast<Part>(p);
      found = true;
    }
  if (!found) {
    std::string valid;
    for (int p = 0; p < kNumParts; ++p) {
      if (!valid.empty()) valid += ", ";
      valid += to_string(static_cast<Part>(p));
    }
    return Status(StatusCode::invalid_argument,
                  "unknown component '" + std::string(pname) + "' (valid: " + valid + ")");
  }
  found = false;
  for (FaultMode m : modes_of(f.part))
    if (to_string(m) == mname) {
      f.mode = m;
      found = true;
    }
  if (!found) {
    std::string valid;
    for (FaultMode m : modes_of(f.part)) {
      if (!valid.empty()) valid += ", ";
      valid += to_string(m);
    }
    return Status(StatusCode::invalid_argument,
                  "unknown fault '" + std::string(mname) + "' for " + std::string(pname) +
                      " (valid: " + valid + ")");
  }
  return f;
}

Expected<FaultSet> parse_fault_set(std::string_view text) {
  FaultSet set;
  std::string_view rest = trim(text);
  if (rest.empty() || rest == "nominal") return set;
  while (!rest.empty()) {
    const auto sep = rest.find_first_of(",+");
    const std::string_view tok = rest.substr(0, sep);
    rest = sep == std::string_view::npos ? std::string_view{} : rest.substr(sep + 1);
    auto f = parse_fault(tok);
    if (!f) return f.error();
    if (set.size() >= kMaxFaults)
      return Status(StatusCode::invalid_argument,
                    "more than " + std::to_string(kMaxFaults) + " faults given");
    if (set.involves(f->circuit, f->part))
      return Status(StatusCode::invalid_argument,
                    "component " + component_name(f->circuit, f->part) +
                        " given more than one fault");
    set.add(*f);
  }
  return set;
}

std::vector<Fault> all_single_faults(bool tank_sensor_fitted) {
  std::vector<Fault> out;
  for (CircuitId c : kCircuits)
    for (int p = 0; p < kNumParts; ++p) {
      const auto part = static_cast<Part>(p);
      if (part == Part::tank_sensor && !tank_sensor_fitted) continue;
      for (FaultMode m : modes_of(part)) out.push_back({c, part, m});
    }
  return out;
}

std::vector<FaultSet> enumerate_fault_sets(std::size_t k, bool tank_sensor_fitted) {
  std::vector<FaultSet> out;
  if (k > kMaxFaults) return out;
  if (k == 0) {
    out.emplace_back();
    return out;
  }
  const std::vector<Fault> singles = all_single_faults(tank_sensor_fitted);
  const std::size_t n = singles.size();
  std::array<std::size_t, kMaxFaults> ix{};
  // Recursive-free enumeration of increasing index tuples i0 < i1 < ... < i(k-1).
  for (std::size_t i = 0; i < k; ++i) ix[i] = i;
  if (k > n) return out;
  while (true) {
    FaultSet s;
    bool ok = true;
    for (std::size_t i = 0; i < k && ok; ++i) ok = s.add(singles[ix[i]]);
    if (ok) out.push_back(s);
    // next combination
    std::size_t i = k;
    while (i > 0 && ix[i - 1] == n - k + (i - 1)) --i;
    if (i == 0) break;
    ++ix[i - 1];
    for (std::size_t j = i; j < k; ++j) ix[j] = ix[j - 1] + 1;
  }
  return out;
}

}  // namespace fsd::ebs
