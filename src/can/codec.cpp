// SPDX-License-Identifier: MIT
#include "fsd/can/codec.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>

namespace fsd::can {

double raw_to_physical(const Signal& s, std::uint64_t raw) noexcept {
  double v = 0.0;
  if (s.value_type == ValueType::float32) {
    v = static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(raw)));
  } else if (s.value_type == ValueType::float64) {
    v = std::bit_cast<double>(raw);
  } else if (s.is_signed) {
    if (s.length < 64 && ((raw >> (s.length - 1)) & 1u)) raw |= ~std::uint64_t{0} << s.length;
    v = static_cast<double>(static_cast<std::int64_t>(raw));
  } else {
    v = static_cast<double>(raw);
  }
  return v * s.factor + s.offset;
}

Expected<std::uint64_t> physical_to_raw(const Signal& s, double physical, bool check_limits) {
  const auto out_of_range = [&](const std::string& why) {
    return Status(StatusCode::out_of_range, "signal '" + s.name + "': " + why);
  };
  if (std::isnan(physical) && s.value_type == ValueType::integer)
    return Status(StatusCode::invalid_argument, "signal '" + s.name + "': value is NaN");
  if (check_limits && s.minimum < s.maximum && std::isfinite(physical)) {
    const double tol = 1e-9 * std::max({1.0, std::abs(s.minimum), std::abs(s.maximum)});
    if (physical < s.minimum - tol || physical > s.maximum + tol)
      return out_of_range(std::to_string(physical) + " outside [" + std::to_string(s.minimum) + ", " +
                          std::to_string(s.maximum) + "]");
  }
  const double scaled = (physical - s.offset) / s.factor;
  if (s.value_type == ValueType::float32)
    return std::uint64_t{std::bit_cast<std::uint32_t>(static_cast<float>(scaled))};
  if (s.value_type == ValueType::float64) return std::bit_cast<std::uint64_t>(scaled);
  if (!std::isfinite(scaled)) return out_of_range("value is not finite");
  const double r = std::round(scaled);
  const unsigned n = s.length;
  if (s.is_signed) {
    const double lo = -std::ldexp(1.0, static_cast<int>(n) - 1);
    const double hi = std::ldexp(1.0, static_cast<int>(n) - 1);  // exclusive
    if (r < lo || r >= hi) return out_of_range("raw " + std::to_string(r) + " does not fit " + std::to_string(n) + " signed bits");
    const auto v = static_cast<std::uint64_t>(static_cast<std::int64_t>(r));
    return n >= 64 ? v : v & ((std::uint64_t{1} << n) - 1);
  }
  if (r < 0.0 || r >= std::ldexp(1.0, static_cast<int>(n)))
    return out_of_range("raw " + std::to_string(r) + " does not fit " + std::to_string(n) + " unsigned bits");
  return static_cast<std::uint64_t>(r);
}

std::string_view value_name(const Signal& s, std::uint64_t raw) noexcept {
  std::int64_t key = static_cast<std::int64_t>(raw);
  if (s.is_signed && s.length < 64 && ((raw >> (s.length - 1)) & 1u))
    key = static_cast<std::int64_t>(raw | (~std::uint64_t{0} << s.length));
  for (const auto& [v, name] : s.values)
    if (v == key) return name;
  return {};
}

namespace {
// Whether every switch on the chain above `s` selects it in `data`.
bool is_selected(const Message& m, const Signal& s, std::span<const std::uint8_t> data) noexcept {
  const Signal* cur = &s;
  std::size_t guard = 0;
  while (cur->mux_switch >= 0 && guard++ <= m.signals.size()) {
    const Signal& sw = m.signals[static_cast<std::size_t>(cur->mux_switch)];
    if (!signal_fits(sw, data.size())) return false;
    const std::uint64_t raw = extract_raw(data, sw);
    bool hit = false;
    for (const MuxRange& r : cur->mux_values) hit = hit || (raw >= r.low && raw <= r.high);
    if (!hit) return false;
    cur = &sw;
  }
  return true;
}
}  // namespace

Status decode_message(const Message& m, const Frame& frame, std::vector<SignalValue>* out) noexcept {
  out->clear();
  // No message text: stays allocation-free.
  if (frame.rtr || frame.length < m.length) return Status(StatusCode::invalid_argument, {});
  const std::span<const std::uint8_t> data(frame.data.data(), frame.length);
  for (std::size_t k = 0; k < m.signals.size(); ++k) {
    const Signal& s = m.signals[k];
    if (!signal_fits(s, data.size())) continue;
    if (s.mux_switch >= 0 && !is_selected(m, s, data)) continue;
    const std::uint64_t raw = extract_raw(data, s);
    out->push_back({static_cast<int>(k), raw, raw_to_physical(s, raw)});
  }
  return Status::ok_status();
}

Expected<Frame> encode_message(const Message& m, std::span<const NamedValue> values, bool check_limits) {
  Frame f;
  f.id = m.id;
  f.extended = m.extended;
  f.fd = m.fd;
  f.length = static_cast<std::uint8_t>(m.fd ? dlc_to_length(length_to_dlc(m.length)) : m.length);
  if (!is_valid(f))
    return Status(StatusCode::invalid_argument,
                  "message " + m.name + " (" + std::to_string(m.length) + " bytes) cannot be sent as a CAN frame");
  const std::span<std::uint8_t> data(f.data.data(), f.length);
  std::vector<int> given;
  for (const NamedValue& v : values) {
    const int k = m.signal_index(v.name);
    if (k < 0)
      return Status(StatusCode::not_found, "message " + m.name + " has no signal '" + std::string(v.name) + "'");
    if (std::find(given.begin(), given.end(), k) != given.end())
      return Status(StatusCode::invalid_argument, "signal '" + std::string(v.name) + "' given twice");
    given.push_back(k);
    const Signal& s = m.signals[static_cast<std::size_t>(k)];
    if (!signal_fits(s, m.length))
      return Status(StatusCode::invalid_argument, "signal '" + s.name + "' does not fit the " +
                                                      std::to_string(m.length) + "-byte message " + m.name);
    auto raw = physical_to_raw(s, v.physical, check_limits);
    if (!raw) return raw.error();
    insert_raw(data, s, *raw);
  }
  for (int k : given) {
    const Signal& s = m.signals[static_cast<std::size_t>(k)];
    if (s.mux_switch >= 0 && !is_selected(m, s, data))
      return Status(StatusCode::invalid_argument,
                    "signal '" + s.name + "' is not selected by the value of multiplexor '" +
                        m.signals[static_cast<std::size_t>(s.mux_switch)].name + "'");
  }
  return f;
}

}  // namespace fsd::can
