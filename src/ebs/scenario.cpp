// SPDX-License-Identifier: MIT
#include "fsd/ebs/scenario.hpp"

#include "option_checks.hpp"

#include <algorithm>
#include <cmath>

namespace fsd::ebs {
namespace {
using detail::fail_why;
using detail::pos;


/// splitmix64: deterministic per-seed parameter spread.
struct SplitMix {
  std::uint64_t s;
  double uniform_pm1() noexcept {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }
};

}  // namespace

std::string_view to_string(Outcome o) noexcept {
  switch (o) {
    case Outcome::detected_checkup: return "detected_checkup";
    case Outcome::detected_driving: return "detected_driving";
    case Outcome::undetected_safe: return "undetected_safe";
    case Outcome::undetected_unsafe: return "undetected_unsafe";
  }
  return "unknown_outcome";
}

bool BrakingRequirement::valid(std::string* why) const {
  if (!pos(initial_speed_mps)) return fail_why(why, "initial_speed_mps must be > 0");
  if (!pos(min_mean_decel_mps2)) return fail_why(why, "min_mean_decel_mps2 must be > 0");
  if (!pos(max_reaction_s)) return fail_why(why, "max_reaction_s must be > 0");
  if (!pos(onset_decel_mps2) || onset_decel_mps2 >= min_mean_decel_mps2)
    return fail_why(why, "onset_decel_mps2 must be in (0, min_mean_decel_mps2)");
  if (!pos(max_stop_time_s)) return fail_why(why, "max_stop_time_s must be > 0");
  if (!pos(manual_max_ebs_bar)) return fail_why(why, "manual_max_ebs_bar must be > 0");
  return true;
}

bool ScenarioOptions::valid(std::string* why) const {
  if (!plant.valid(why) || !checkup.valid(why) || !monitor.valid(why) || !requirement.valid(why))
    return false;
  if (!pos(dt_s)) return fail_why(why, "dt_s must be finite and > 0");
  if (!pos(control_period_s) || control_period_s < dt_s)
    return fail_why(why, "control_period_s must be >= dt_s");
  const double n = control_period_s / dt_s;
  if (std::abs(n - std::round(n)) > 1e-6)
    return fail_why(why, "control_period_s must be an integer multiple of dt_s");
  if (!(std::isfinite(drive_s) && drive_s >= 0.0) ||
      !(std::isfinite(manual_drive_s) && manual_drive_s >= 0.0))
    return fail_why(why, "drive_s and manual_drive_s must be finite and >= 0");
  if (!(std::isfinite(parameter_spread) && parameter_spread >= 0.0 && parameter_spread < 0.5))
    return fail_why(why, "parameter_spread must be in [0, 0.5)");
  if (!(std::isfinite(trace_period_s) && trace_period_s >= 0.0))
    return fail_why(why, "trace_period_s must be finite and >= 0");
  return true;
}

StopResult simulate_stop(EbsCircuit plant, const BrakingRequirement& req, double dt) noexcept {
  StopResult r;
  const ValveCommands fire = ValveCommands::all(false);
  double v = req.initial_speed_mps, x = 0.0, v_on = v, x_on = 0.0, t = 0.0;
  bool onset = false;
  while (t < req.max_stop_time_s) {
    if (!plant.step(fire, dt)) return r;
    t += dt;
    const double a = plant.deceleration_mps2();
    if (!onset && a >= req.onset_decel_mps2) {
      onset = true;
      r.reaction_s = t;
      v_on = v;
      x_on = x;
    }
    v -= a * dt;
    if (v <= 0.0) {
      x += 0.5 * (v + a * dt) * (v + a * dt) / std::max(a, 1e-9);  // exact last partial step
      r.stopped = true;
      break;
    }
    x += v * dt;
  }
  r.stop_time_s = t;
  r.distance_m = x;
  if (onset && x > x_on) r.mean_decel_mps2 = v_on * v_on / (2.0 * (x - x_on));
  if (!r.stopped && onset) r.mean_decel_mps2 = std::min(r.mean_decel_mps2, (v_on - std::max(v, 0.0)) / t);
  return r;
}

EbsParams scenario_params(const ScenarioOptions& o) {
  EbsParams p = o.plant;
  if (o.parameter_spread <= 0.0) return p;
  SplitMix rng{o.seed * 0xD1B54A32D192ED03ull + 7};
  auto jit = [&](double& v) { v *= 1.0 + o.parameter_spread * rng.uniform_pm1(); };
  for (CircuitParams& c : p.circuit) {
    for (double* v : {&c.tank_volume_L, &c.inlet_volume_L, &c.outlet_volume_L, &c.supply_volume_L,
                      &c.cylinder_volume_L, &c.tank_line_R, &c.supply_line_R, &c.cylinder_line_R,
                      &c.valve_R, &c.exhaust_R, &c.regulator_R, &c.hydraulic_gain})
      jit(*v);
    // Set-point and fill pressure vary less than the flow paths (regulator tolerance).
    c.regulator_set_bar *= 1.0 + 0.25 * o.parameter_spread * rng.uniform_pm1();
    c.fill_pressure_bar *= 1.0 + 0.25 * o.parameter_spread * rng.uniform_pm1();
  }
  return p;
}

namespace {

/// The check-up's and the monitor's options with the sensors of the (possibly spread)
/// plant: they decode what the plant's sensors actually report.
CheckupOptions checkup_options_for(const ScenarioOptions& opt, const EbsParams& params) {
  CheckupOptions co = opt.checkup;
  co.tank_sensor = params.tank_sensor;
  co.line_sensor = params.line_sensor;
  co.brake_sensor = params.brake_sensor;
  co.tank_sensor_fitted = params.tank_sensor_fitted;
  co.period_s = opt.control_period_s;
  return co;
}

MonitorOptions monitor_options_for(const ScenarioOptions& opt, const EbsParams& params) {
  MonitorOptions mo = opt.monitor;
  mo.tank_sensor = params.tank_sensor;
  mo.line_sensor = params.line_sensor;
  mo.brake_sensor = params.brake_sensor;
  mo.tank_sensor_fitted = params.tank_sensor_fitted;
  return mo;
}

/// One scenario in simulation: the plant, the clock (time t and control period count k,
/// which also picks the traced periods) and the result with its trace.
struct ScenarioRun {
  ScenarioRun(const ScenarioOptions& o, const EbsParams& p, EbsCircuit&& pl, StartMode mode)
      : opt(o),
        params(p),
        plant(std::move(pl)),
        n_sub(static_cast<int>(std::lround(o.control_period_s / o.dt_s))),
        trace_every(o.trace_period_s > 0.0
                        ? std::max(1L, std::lround(o.trace_period_s / o.control_period_s))
                        : 0) {
    res.mode = mode;
  }

  const ScenarioOptions& opt;
  const EbsParams& params;
  EbsCircuit plant;
  ScenarioResult res;
  const int n_sub;
  const long trace_every;
  long k = 0;
  double t = 0.0;

  void record(const SensorVoltages& v, const ValveCommands& cmd, CheckupStep st, bool trig) {
    if (!trace_every || k % trace_every != 0) return;
    TraceSample s;
    s.t_s = t;
    for (std::size_t c = 0; c < kNumCircuits; ++c) {
      s.truth[c] = plant.state(static_cast<CircuitId>(c));
      s.brake_bar[c] = plant.brake_bar(static_cast<CircuitId>(c));
    }
    s.measured = decode(v, params.tank_sensor, params.line_sensor, params.brake_sensor,
                        params.tank_sensor_fitted);
    s.valves = cmd;
    s.step = st;
    s.monitor_triggered = trig;
    res.trace.push_back(s);
  }

  /// One control period of the plant under fixed valve commands.
  void advance(const ValveCommands& cmd) {
    for (int i = 0; i < n_sub; ++i) plant.step(cmd, opt.dt_s);
  }

  /// 1. Check-up until it passes or fails (it always ends by its own timeouts; false when
  /// the guard bound is hit).
  bool run_checkup(CheckupSequence& seq, CheckupOutput& out) {
    const double guard_s = 60.0;
    for (;; ++k) {
      const SensorVoltages v = plant.read_sensors(opt.sensor_noise);
      out = seq.step(t, v);
      record(v, out.valves, out.step, false);
      if (out.done()) return true;
      if (t > guard_s) return false;
      advance(out.valves);
      t = static_cast<double>(k + 1) * opt.control_period_s;
    }
  }

  /// 2m. Manual driving: EBS valves unpowered; any EBS brake pressure is a hazard.
  void drive_manual() {
    const ValveCommands off = ValveCommands::all(false);
    const long n = std::lround(opt.manual_drive_s / opt.control_period_s);
    for (long i = 0; i < n; ++i, ++k) {
      advance(off);
      t += opt.control_period_s;
      for (std::size_t c = 0; c < kNumCircuits; ++c)
        res.manual_max_ebs_bar =
            std::max(res.manual_max_ebs_bar, plant.state(static_cast<CircuitId>(c)).hydraulic_bar);
      if (trace_every) record(plant.read_sensors(false), off, CheckupStep::passed, false);
    }
    res.outcome = res.manual_max_ebs_bar > opt.requirement.manual_max_ebs_bar
                      ? Outcome::undetected_unsafe
                      : Outcome::undetected_safe;
  }

  /// 3a. Autonomous driving with the monitor; true when it triggered.
  bool drive_autonomous(DrivingMonitor& mon) {
    mon.start(t);
    const long n = std::lround(opt.drive_s / opt.control_period_s);
    ValveCommands cmd = ValveCommands::all(true);
    for (long i = 0; i < n; ++i, ++k) {
      advance(cmd);
      t += opt.control_period_s;
      const SensorVoltages v = plant.read_sensors(opt.sensor_noise);
      const MonitorOutput m = mon.step(t, v);
      cmd = m.valves;
      record(v, cmd, CheckupStep::passed, m.triggered);
      if (m.triggered) {
        res.detect_time_s = t;
        res.reason = m.reason;
        res.circuit = m.circuit;
        return true;
      }
    }
    return false;
  }

  /// Continues the trace through the emergency stop itself (one second), for plots.
  void trace_stop() {
    const ValveCommands fire = ValveCommands::all(false);
    const long m = std::lround(1.0 / opt.control_period_s);
    for (long i = 0; i < m; ++i, ++k) {
      advance(fire);
      t += opt.control_period_s;
      record(plant.read_sensors(opt.sensor_noise), fire, CheckupStep::passed, true);
    }
  }
};

}  // namespace

Expected<ScenarioResult> run_scenario(const ScenarioOptions& opt, const FaultSet& faults,
                                      StartMode mode) {
  std::string why;
  if (!opt.valid(&why)) return Status(StatusCode::invalid_argument, "ScenarioOptions: " + why);
  if (mode != StartMode::manual && mode != StartMode::autonomous)
    return Status(StatusCode::invalid_argument, "unknown StartMode value");
  const EbsParams params = scenario_params(opt);
  auto plant_or = EbsCircuit::create(
      params, faults,
      mode == StartMode::manual ? ManualValve::vent_for_manual : ManualValve::closed_for_autonomous,
      opt.seed);
  if (!plant_or) return plant_or.error();
  if (opt.dt_s > plant_or->max_step_s())
    return Status(StatusCode::invalid_argument,
                  "dt_s " + std::to_string(opt.dt_s) + " s exceeds the stable step " +
                      std::to_string(plant_or->max_step_s()) + " s for these parameters/faults");
  auto seq_or = CheckupSequence::create(checkup_options_for(opt, params), mode);
  if (!seq_or) return seq_or.error();
  auto mon_or = DrivingMonitor::create(monitor_options_for(opt, params));
  if (!mon_or) return mon_or.error();

  ScenarioRun run(opt, params, std::move(*plant_or), mode);
  ScenarioResult& res = run.res;
  CheckupOutput out;
  if (!run.run_checkup(*seq_or, out)) return Status(StatusCode::internal, "check-up did not terminate");
  res.checkup_end_s = run.t;
  if (!out.passed()) {
    res.outcome = Outcome::detected_checkup;
    res.failed_step = out.failed_in;
    res.reason = out.reason;
    res.circuit = out.circuit;
    return std::move(res);
  }
  if (mode == StartMode::manual) {
    run.drive_manual();
    return std::move(res);
  }
  // 2a. "Ready": would the EBS work right now?
  res.stop_at_ready = simulate_stop(run.plant, opt.requirement, opt.dt_s);
  const bool triggered = run.drive_autonomous(*mon_or);
  // 4a. The emergency stop that follows (monitor trigger, or a remote stop at the end).
  res.stop_at_end = simulate_stop(run.plant, opt.requirement, opt.dt_s);
  if (run.trace_every) run.trace_stop();
  const bool ok = res.stop_at_ready.meets(opt.requirement) && res.stop_at_end.meets(opt.requirement);
  if (!ok) res.outcome = Outcome::undetected_unsafe;  // "ready" while the EBS could not brake
  else res.outcome = triggered ? Outcome::detected_driving : Outcome::undetected_safe;
  return std::move(res);
}

}  // namespace fsd::ebs
