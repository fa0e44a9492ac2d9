// SPDX-License-Identifier: MIT
#include "fsd/ebs/pneumatic_circuit.hpp"

#include "option_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fsd::ebs {
namespace {
using detail::pos;

bool fail(std::string* why, const char* msg) {
  if (why) *why = msg;
  return false;
}

}  // namespace

double SensorSpec::to_volts(double p_bar) const noexcept {
  const double v = zero_V + span_V * p_bar / full_scale_bar;
  return std::clamp(v, zero_V, zero_V + span_V);  // the sensor saturates at its range
}

double SensorSpec::to_bar(double volts) const noexcept {
  if (!(volts >= valid_min_V && volts <= valid_max_V))  // also rejects NaN
    return std::numeric_limits<double>::quiet_NaN();
  return (volts - zero_V) / span_V * full_scale_bar;
}

bool SensorSpec::valid(std::string* why) const {
  if (!pos(full_scale_bar)) return fail(why, "sensor full_scale_bar must be finite and > 0");
  if (!(std::isfinite(noise_bar) && noise_bar >= 0.0))
    return fail(why, "sensor noise_bar must be finite and >= 0");
  if (!(std::isfinite(nominal_bar) && nominal_bar >= 0.0 && nominal_bar <= full_scale_bar))
    return fail(why, "sensor nominal_bar must be in [0, full_scale_bar]");
  if (!pos(span_V) || !std::isfinite(zero_V)) return fail(why, "sensor zero_V/span_V invalid");
  if (!(valid_min_V < zero_V && valid_max_V > zero_V + span_V))
    return fail(why, "sensor valid band must enclose [zero_V, zero_V + span_V]");
  if (!(valid_min_V > 0.0)) return fail(why, "sensor valid_min_V must be > 0 so 0 V reads as open");
  return true;
}

bool FaultMagnitudes::valid(std::string* why) const {
  if (!pos(large_leak_R) || !pos(small_leak_R) || large_leak_R >= small_leak_R)
    return fail(why, "leak resistances must be > 0 and large_leak_R < small_leak_R");
  if (!(pos(partially_blocked_factor) && partially_blocked_factor > 1.0 &&
        blocked_factor > partially_blocked_factor && std::isfinite(blocked_factor)))
    return fail(why, "blocking factors must satisfy 1 < partially_blocked < blocked");
  if (!(pos(regulator_too_high_factor) && regulator_too_high_factor > 1.0))
    return fail(why, "regulator_too_high_factor must be > 1");
  if (!(pos(regulator_too_low_factor) && regulator_too_low_factor < 1.0))
    return fail(why, "regulator_too_low_factor must be in (0, 1)");
  if (!(pos(regulator_low_flow_factor) && regulator_low_flow_factor > 1.0))
    return fail(why, "regulator_low_flow_factor must be > 1");
  if (!pos(hydraulic_leak_ratio)) return fail(why, "hydraulic_leak_ratio must be > 0");
  if (!(pos(wrong_transfer_factor) && wrong_transfer_factor != 1.0))
    return fail(why, "wrong_transfer_factor must be > 0 and != 1");
  return true;
}

bool CircuitParams::valid(std::string* why) const {
  for (double v : {tank_volume_L, inlet_volume_L, outlet_volume_L, supply_volume_L,
                   cylinder_volume_L})
    if (!pos(v)) return fail(why, "volumes must be finite and > 0 [L]");
  for (double r : {tank_line_R, supply_line_R, cylinder_line_R, valve_R, exhaust_R, vent_R,
                   regulator_R, regulator_relief_R})
    if (!pos(r)) return fail(why, "resistances must be finite and > 0 [s/L]");
  if (!pos(regulator_set_bar)) return fail(why, "regulator_set_bar must be finite and > 0");
  if (!(pos(fill_pressure_bar) && fill_pressure_bar > regulator_set_bar))
    return fail(why, "fill_pressure_bar must exceed regulator_set_bar");
  if (!(std::isfinite(cylinder_preload_bar) && cylinder_preload_bar >= 0.0 &&
        cylinder_preload_bar < regulator_set_bar))
    return fail(why, "cylinder_preload_bar must be in [0, regulator_set_bar)");
  if (!pos(hydraulic_gain)) return fail(why, "hydraulic_gain must be finite and > 0");
  if (!pos(hydraulic_time_constant_s))
    return fail(why, "hydraulic_time_constant_s must be finite and > 0");
  if (!(std::isfinite(decel_per_bar_mps2) && decel_per_bar_mps2 >= 0.0))
    return fail(why, "decel_per_bar_mps2 must be finite and >= 0");
  return true;
}

bool EbsParams::valid(std::string* why) const {
  for (const auto& c : circuit)
    if (!c.valid(why)) return false;
  for (const SensorSpec* s : {&tank_sensor, &line_sensor, &brake_sensor})
    if (!s->valid(why)) return false;
  if (!faults.valid(why)) return false;
  if (!pos(grip_limit_mps2)) return fail(why, "grip_limit_mps2 must be finite and > 0");
  return true;
}

Expected<EbsCircuit> EbsCircuit::create(const EbsParams& params, const FaultSet& faults,
                                        ManualValve manual_valve, std::uint64_t noise_seed) {
  std::string why;
  if (!params.valid(&why)) return Status(StatusCode::invalid_argument, "EbsParams: " + why);
  if (manual_valve != ManualValve::closed_for_autonomous &&
      manual_valve != ManualValve::vent_for_manual)
    return Status(StatusCode::invalid_argument, "unknown ManualValve value");
  EbsCircuit e;
  e.p_ = params;
  if (Status s = e.set_faults(faults); !s.ok()) return s;
  e.rng_ = noise_seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
  if (e.rng_ == 0) e.rng_ = 1;
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    const bool wrong = faults.mode_of(static_cast<CircuitId>(c), Part::manual_valve) ==
                       FaultMode::wrong_position;
    const ManualValve actual =
        wrong ? (manual_valve == ManualValve::vent_for_manual ? ManualValve::closed_for_autonomous
                                                              : ManualValve::vent_for_manual)
              : manual_valve;
    e.mv_actual_[c] = actual;
    CircuitState x{};
    // Vented for manual mode (as chosen) -> empty; otherwise the tank was just filled.
    const bool vented = manual_valve == ManualValve::vent_for_manual &&
                        actual == ManualValve::vent_for_manual;
    x.tank_bar = vented ? 0.0 : params.circuit[c].fill_pressure_bar;
    x.valve_open = true;
    e.x_[c] = x;
  }
  e.derive();
  return e;
}

Status EbsCircuit::set_faults(const FaultSet& faults) {
  for (const Fault& f : faults) {
    if (f.part == Part::tank_sensor && !p_.tank_sensor_fitted)
      return Status(StatusCode::invalid_argument,
                    "fault " + to_string(f) + " on a tank sensor that is not fitted");
    if (f.part == Part::manual_valve && faults_.mode_of(f.circuit, f.part) == FaultMode::none &&
        max_step_s_ > 0.0)
      return Status(StatusCode::invalid_argument,
                    "manual_valve:wrong_position can only be set when the circuit is created");
  }
  faults_ = faults;
  if (max_step_s_ > 0.0) derive();
  return {};
}

void EbsCircuit::derive() noexcept {
  const FaultMagnitudes& m = p_.faults;
  double tau_min = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    const auto id = static_cast<CircuitId>(c);
    const CircuitParams& cp = p_.circuit[c];
    Derived& d = d_[c];
    auto conn = [&](Part part, double R, double* g_leak) {
      *g_leak = 0.0;
      switch (faults_.mode_of(id, part)) {
        case FaultMode::large_leakage: *g_leak = 1.0 / m.large_leak_R; return R;
        case FaultMode::small_leakage: *g_leak = 1.0 / m.small_leak_R; return R;
        case FaultMode::partially_blocked: return R * m.partially_blocked_factor;
        case FaultMode::blocked: return R * m.blocked_factor;
        default: return R;
      }
    };
    d.R_tank_line = conn(Part::tank_line, cp.tank_line_R, &d.g_leak_inlet);
    d.R_supply_line = conn(Part::supply_line, cp.supply_line_R, &d.g_leak_supply);
    d.R_cyl_line = conn(Part::cylinder_line, cp.cylinder_line_R, &d.g_leak_cyl);
    d.reg_set = cp.regulator_set_bar;
    d.R_reg = cp.regulator_R;
    switch (faults_.mode_of(id, Part::regulator)) {
      case FaultMode::no_regulation: d.reg_set = std::numeric_limits<double>::infinity(); break;
      case FaultMode::too_high: d.reg_set *= m.regulator_too_high_factor; break;
      case FaultMode::too_low: d.reg_set *= m.regulator_too_low_factor; break;
      case FaultMode::low_flow_rate: d.R_reg *= m.regulator_low_flow_factor; break;
      default: break;
    }
    d.hyd_gain = cp.hydraulic_gain;
    d.hyd_leak_ratio = 0.0;
    switch (faults_.mode_of(id, Part::cylinder)) {
      case FaultMode::hydraulic_leakage: d.hyd_leak_ratio = m.hydraulic_leak_ratio; break;
      case FaultMode::wrong_transfer_function: d.hyd_gain *= m.wrong_transfer_factor; break;
      default: break;
    }
    d.valve_mode = faults_.mode_of(id, Part::electric_valve);
    d.sensor_mode = {faults_.mode_of(id, Part::tank_sensor), faults_.mode_of(id, Part::line_sensor),
                     faults_.mode_of(id, Part::brake_sensor)};
    // Time constant of every node: volume / sum of attached conductances.
    const bool vent = mv_actual_[c] == ManualValve::vent_for_manual;
    const double g_cyl_open = 1.0 / (cp.valve_R + d.R_cyl_line);
    const double g_cyl_exh = 1.0 / (cp.exhaust_R + d.R_cyl_line);
    const double taus[] = {
        cp.tank_volume_L / (1.0 / d.R_tank_line + (vent ? 1.0 / cp.vent_R : 0.0)),
        cp.inlet_volume_L / (1.0 / d.R_tank_line + 1.0 / d.R_reg + d.g_leak_inlet),
        cp.outlet_volume_L / (1.0 / d.R_reg + 1.0 / cp.regulator_relief_R + 1.0 / d.R_supply_line),
        cp.supply_volume_L / (1.0 / d.R_supply_line + g_cyl_open + d.g_leak_supply),
        cp.cylinder_volume_L / (std::max(g_cyl_open, g_cyl_exh) + d.g_leak_cyl),
        cp.hydraulic_time_constant_s / (1.0 + d.hyd_leak_ratio)};
    for (double t : taus) tau_min = std::min(tau_min, t);
  }
  max_step_s_ = 0.2 * tau_min;
}

bool EbsCircuit::step(const ValveCommands& cmd, double dt, const std::array<double, kNumCircuits>& pedal) noexcept {
  if (!(dt > 0.0 && dt <= max_step_s_ * (1.0 + 1e-9))) return false;
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    pedal_[c] = std::isfinite(pedal[c]) ? std::max(0.0, pedal[c]) : 0.0;
    const CircuitParams& cp = p_.circuit[c];
    const Derived& d = d_[c];
    CircuitState& x = x_[c];
    // Electric valve spool: spring opens it when de-energised (fail-safe).
    switch (d.valve_mode) {
      case FaultMode::always_open: x.valve_open = true; break;
      case FaultMode::always_closed: x.valve_open = false; break;
      case FaultMode::no_reset_to_open:  // broken spring: closes, never re-opens
        if (cmd.energised[c]) x.valve_open = false;
        break;
      default: x.valve_open = !cmd.energised[c]; break;
    }
    const double T = x.tank_bar, I = x.inlet_bar, O = x.outlet_bar, S = x.supply_bar,
                 C = x.cylinder_bar;
    const double q_vent = mv_actual_[c] == ManualValve::vent_for_manual ? T / cp.vent_R : 0.0;
    const double q_ti = (T - I) / d.R_tank_line;
    // Relieving regulator: feeds O up to min(inlet, set); vents O above that.
    const double target = std::min(I, d.reg_set);
    const double q_reg = target > O ? (target - O) / d.R_reg : 0.0;
    const double q_relief = O > target ? (O - target) / cp.regulator_relief_R : 0.0;
    const double q_os = (O - S) / d.R_supply_line;
    const double q_sc = x.valve_open ? (S - C) / (cp.valve_R + d.R_cyl_line) : 0.0;
    const double q_ex = x.valve_open ? 0.0 : C / (cp.exhaust_R + d.R_cyl_line);
    x.tank_bar = T + dt * (-q_ti - q_vent) / cp.tank_volume_L;
    x.inlet_bar = I + dt * (q_ti - q_reg - I * d.g_leak_inlet) / cp.inlet_volume_L;
    x.outlet_bar = O + dt * (q_reg - q_relief - q_os) / cp.outlet_volume_L;
    x.supply_bar = S + dt * (q_os - q_sc - S * d.g_leak_supply) / cp.supply_volume_L;
    x.cylinder_bar = C + dt * (q_sc - q_ex - C * d.g_leak_cyl) / cp.cylinder_volume_L;
    // Air cylinder pushes the master cylinder once the return-spring preload is beaten.
    const double h_target = d.hyd_gain * std::max(0.0, C - cp.cylinder_preload_bar);
    const double H = x.hydraulic_bar;
    x.hydraulic_bar = H + dt * (h_target - H * (1.0 + d.hyd_leak_ratio)) / cp.hydraulic_time_constant_s;
  }
  return true;
}

double EbsCircuit::brake_bar(CircuitId c) const noexcept {
  return std::max(x_[idx(c)].hydraulic_bar, pedal_[idx(c)]);
}

double EbsCircuit::deceleration_mps2() const noexcept {
  double a = 0.0;
  for (std::size_t c = 0; c < kNumCircuits; ++c)
    a += p_.circuit[c].decel_per_bar_mps2 * brake_bar(static_cast<CircuitId>(c));
  return std::min(a, p_.grip_limit_mps2);
}

double EbsCircuit::air_content_barL(CircuitId c) const noexcept {
  const CircuitParams& cp = p_.circuit[idx(c)];
  const CircuitState& x = x_[idx(c)];
  return cp.tank_volume_L * x.tank_bar + cp.inlet_volume_L * x.inlet_bar +
         cp.outlet_volume_L * x.outlet_bar + cp.supply_volume_L * x.supply_bar +
         cp.cylinder_volume_L * x.cylinder_bar;
}

double EbsCircuit::noise() noexcept {
  // xorshift64*; the sum of four uniforms (Irwin-Hall) approximates a unit Gaussian
  // bounded at +-3.46 sigma, cheap enough to run at every control period.
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    rng_ ^= rng_ >> 12;
    rng_ ^= rng_ << 25;
    rng_ ^= rng_ >> 27;
    const std::uint64_t r = rng_ * 0x2545F4914F6CDD1Dull;
    sum += static_cast<double>(r >> 11) * (1.0 / 9007199254740992.0);
  }
  return (sum - 2.0) * 1.7320508075688772;
}

double EbsCircuit::sensor_out(const SensorSpec& s, FaultMode m, double truth,
                              bool with_noise) noexcept {
  switch (m) {
    case FaultMode::output_disconnected: return 0.0;
    case FaultMode::constant_low: return s.to_volts(0.0);
    case FaultMode::constant_nominal: return s.to_volts(s.nominal_bar);
    case FaultMode::constant_high: return s.to_volts(s.full_scale_bar);
    default: break;
  }
  const double n = with_noise && s.noise_bar > 0.0 ? s.noise_bar * noise() : 0.0;
  return s.to_volts(truth + n);
}

SensorVoltages EbsCircuit::read_sensors(bool with_noise) noexcept {
  SensorVoltages v{};
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    const Derived& d = d_[c];
    const CircuitState& x = x_[c];
    v[c].tank_V = p_.tank_sensor_fitted
                      ? sensor_out(p_.tank_sensor, d.sensor_mode[0], x.inlet_bar, with_noise)
                      : std::numeric_limits<double>::quiet_NaN();
    v[c].line_V = sensor_out(p_.line_sensor, d.sensor_mode[1], x.supply_bar, with_noise);
    v[c].brake_V = sensor_out(p_.brake_sensor, d.sensor_mode[2],
                              brake_bar(static_cast<CircuitId>(c)), with_noise);
  }
  return v;
}

}  // namespace fsd::ebs
