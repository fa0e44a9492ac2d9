// SPDX-License-Identifier: MIT
#pragma once
// The closed-loop runner: the truth vehicle driven by any Driver through a
// scenario, scored by the FS rules. Deterministic: same scenario, options and
// driver give the same result and the same log, bit for bit.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "fsd/sim/cone_contact.hpp"
#include "fsd/sim/driver.hpp"
#include "fsd/sim/lap_timer.hpp"
#include <optional>
#include "fsd/sim/scenario.hpp"
#include "fsd/sim/skidpad_scoring.hpp"
#include "fsd/sim/truth_vehicle.hpp"

namespace fsd::sim {

struct RunOptions {
  int laps = 10;                  ///< trackdrive laps (autocross always 1)
  double physics_rate_hz = 500.0;
  double control_rate_hz = 100.0;
  double log_rate_hz = 50.0;
  double time_limit_s = 0.0;      ///< 0: 3 x the QSS bound of the run + 60 s
  double doo_penalty_s = 2.0;     ///< per cone down or out
  double off_course_penalty_s = 10.0;
  double lost_distance_m = 8.0;   ///< DNF when this far from the centerline
  double stuck_time_s = 10.0;     ///< DNF when slower than 0.2 m/s this long while racing
  VehicleParams vehicle{};
  bool simulate_sensors = true;   ///< poll the sensor suite and hand readings to the driver
  SensorSuiteOptions sensors{};
  std::uint64_t seed = 1;         ///< sensor noise

  bool valid(std::string* why = nullptr) const {
    auto fail = [&](const std::string& m) {
      if (why) *why = m;
      return false;
    };
    if (laps < 1 || laps > 1000) return fail("laps must be in [1, 1000]");
    if (!(physics_rate_hz >= 200.0 && physics_rate_hz <= 10000.0)) return fail("physics_rate_hz must be in [200, 10000]");
    if (!(control_rate_hz > 0.0 && control_rate_hz <= physics_rate_hz)) return fail("control_rate_hz must be in (0, physics_rate_hz]");
    if (std::abs(std::remainder(physics_rate_hz / control_rate_hz, 1.0)) > 1e-9)
      return fail("physics_rate_hz must be a multiple of control_rate_hz");
    if (!(log_rate_hz > 0.0 && log_rate_hz <= physics_rate_hz)) return fail("log_rate_hz must be in (0, physics_rate_hz]");
    if (!(time_limit_s >= 0.0)) return fail("time_limit_s must be >= 0");
    if (!(doo_penalty_s >= 0.0 && off_course_penalty_s >= 0.0)) return fail("penalties must be >= 0");
    if (!(lost_distance_m > 0.0 && stuck_time_s > 0.0)) return fail("lost_distance_m and stuck_time_s must be > 0");
    std::string v;
    if (!vehicle.valid(&v)) return fail("vehicle: " + v);
    if (simulate_sensors && !sensors.valid(&v)) return fail("sensors." + v);
    return true;
  }
};

struct LapResult {
  double time_s = 0.0;
  double bound_s = 0.0;
  double ratio = 0.0;  ///< time / bound
  /// Lap 1 of a trackdrive or autocross only (0 otherwise): the QSS bound of this lap for a
  /// car that starts at rest at the start pose (qss_time_from_rest), and time / that bound.
  /// `bound_s` stays the flying lap, which a lap from a standing start cannot reach.
  double standing_bound_s = 0.0;
  double standing_ratio = 0.0;
  int doo = 0;
  int off_course = 0;
};

struct LogRow {
  double t_s;
  double x_m, y_m, yaw_rad, vx_mps, vy_mps, yaw_rate_radps, ax_mps2, ay_mps2;
  double steer_cmd_rad, force_cmd_N, steer_rad, force_N;
  double s_m, lateral_error_m;
  int lap;
  // Sensor health: the latest delivered values (NaN / -1 when none yet).
  int gnss_fix;  ///< 0 RTK, 1 degraded, -1 no reading in the last 0.5 s
  double gnss_x_m, gnss_y_m, gss_vx_mps, imu_yaw_rate_radps;
  int gss_ok;    ///< a GSS reading in the last 0.1 s
  int cones_seen;         ///< cones in the latest detector frame
  int false_cones_seen;   ///< of them: not a real cone
  int wrong_colour_seen;  ///< of them: a real cone reported with another known colour
};

struct RunResult {
  Discipline discipline = Discipline::trackdrive;
  bool finished = false;   ///< completed the discipline and came to rest
  bool dnf = false;
  std::string dnf_reason;
  std::vector<LapResult> laps;
  int doo_total = 0;
  int off_course_total = 0;
  double max_lateral_error_m = 0.0;
  double sim_time_s = 0.0;
  /// Discipline time with penalties: trackdrive/autocross sum of laps,
  /// acceleration the run, skidpad the mean of the timed laps.
  double time_s = 0.0;
  double penalised_time_s = 0.0;
  SkidpadResult skidpad;            ///< skidpad only
  bool stopped_in_exit_lane = false;  ///< acceleration and skidpad
  /// Lap events: where the car came to rest, along the lane from the timekeeping line
  /// (negative: before it; rules: after the last lap it crosses the line, then stops).
  double stop_past_line_m = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::size_t> hit_cones;  ///< indices into world_cones(track)
  std::vector<LogRow> log;
};

struct Progress {
  double t_s;
  int laps_done;
  int laps_total;
  double speed_mps;
};

template <Driver D>
RunResult run(const Scenario& sc, D& driver, const RunOptions& opt,
              const std::function<void(const Progress&)>& on_progress = {}) {
  RunResult res;
  res.discipline = sc.discipline;
  const auto refuse = [&](const std::string& why) {  // nothing runs on impossible options
    res.dnf = true;
    res.dnf_reason = why;
    return res;
  };
  if (std::string why; !opt.valid(&why)) return refuse("invalid RunOptions: " + why);
  const ReferencePath& path = *sc.path;
  const double dt = 1.0 / opt.physics_rate_hz;
  const long control_every = std::lround(opt.physics_rate_hz / opt.control_rate_hz);
  const long log_every = std::max(1L, std::lround(opt.physics_rate_hz / opt.log_rate_hz));
  const bool lap_event = sc.discipline == Discipline::trackdrive || sc.discipline == Discipline::autocross;
  const int laps_target = sc.discipline == Discipline::trackdrive ? opt.laps
                          : sc.discipline == Discipline::autocross ? 1
                          : sc.discipline == Discipline::skidpad ? 4 : 1;

  const double bound_total = lap_event ? sc.profile.flying_lap_s * laps_target
                                       : detail::profile_time(sc.profile.speed_mps, path.spacing_m(), false);
  const double time_limit = opt.time_limit_s > 0.0 ? opt.time_limit_s : 3.0 * bound_total + 60.0;

  auto created = TruthVehicle::create(opt.vehicle, sc.track.start);
  if (!created) return refuse(created.error().message());
  TruthVehicle& car = *created;
  ConeContact contact(world_cones(sc.track), opt.vehicle);
  std::vector<LineCrossingDetector> lines;
  for (const auto& t : sc.timing) lines.emplace_back(t.line, t.forward, 1.0);
  SkidpadScorer skidpad;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  res.log.reserve(static_cast<std::size_t>(time_limit * opt.log_rate_hz) + 16);
  std::optional<SensorSuite> sensors;
  if (opt.simulate_sensors) {
    auto suite = SensorSuite::create(opt.sensors, world_cones(sc.track), opt.seed);
    if (!suite) return refuse(suite.error().message());
    sensors.emplace(std::move(*suite));
  }
  SensorFrame frame;
  VehicleCommand cmd;
  double s_hint = path.project(sc.track.start.translation()).s_m;
  const double s_start = s_hint;  // the car starts at rest here
  double lap_start_t = -1.0, lap_start_s = 0.0, run_start_t = -1.0;
  int doo_lap = 0, oc_lap = 0, laps_done = 0;
  bool off_course = false, racing_done = false;
  double slow_since = 0.0;
  double next_progress = 0.0;

  auto lap_bound = [&](double s0, double s1) {
    if (lap_event) return sc.profile.flying_lap_s;
    // Open paths: QSS time over the lap's stretch of the path (from a standing
    // start for acceleration).
    double t = 0.0;
    const auto& v = sc.discipline == Discipline::acceleration ? sc.profile.standing_speed_mps
                                                              : sc.profile.speed_mps;
    for (std::size_t i = static_cast<std::size_t>(s0 / path.spacing_m());
         i + 1 < v.size() && path.s_of(i) < s1; ++i)
      t += 2.0 * path.spacing_m() / std::max(v[i] + v[i + 1], 1e-3);
    return t;
  };
  auto close_lap = [&](double t, double s) {
    LapResult lap;
    lap.time_s = t - lap_start_t;
    lap.bound_s = lap_bound(lap_start_s, s);
    lap.ratio = lap.bound_s > 0.0 ? lap.time_s / lap.bound_s : 0.0;
    if (lap_event && res.laps.empty()) {
      lap.standing_bound_s = qss_time_from_rest(path, sc.profile, opt.vehicle, s_start, lap_start_s, path.length_m());
      lap.standing_ratio = lap.standing_bound_s > 0.0 ? lap.time_s / lap.standing_bound_s : 0.0;
    }
    lap.doo = doo_lap;
    lap.off_course = oc_lap;
    res.laps.push_back(lap);
    doo_lap = oc_lap = 0;
  };

  for (long step = 0;; ++step) {
    const TruthSample before = car.truth();
    if (sensors) sensors->poll(before);
    if (step % control_every == 0) {
      DriverInput in;
      in.t_s = before.t_s;
      in.truth = before;
      if (sensors) {
        sensors->deliver(before.t_s, frame);
        in.sensors = &frame;
      }
      cmd = driver.step(in);
    }
    car.step(cmd, dt);
    const TruthSample now = car.truth();
    const Eigen::Vector2d p0 = before.pose.translation(), p1 = now.pose.translation();

    // Timekeeping.
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const auto tc = lines[k].update(p0, before.t_s, p1, now.t_s);
      if (!tc || racing_done) continue;
      const double s_line = sc.timing[k].s_m;
      if (sc.discipline == Discipline::acceleration) {
        if (k == 0 && run_start_t < 0.0) {
          run_start_t = lap_start_t = *tc;
        } else if (k == 1 && run_start_t >= 0.0) {
          close_lap(*tc, s_line);
          laps_done = 1;
        }
      } else {
        if (sc.discipline == Discipline::skidpad) skidpad.crossing(*tc);
        if (lap_start_t >= 0.0) {
          close_lap(*tc, sc.discipline == Discipline::skidpad ? s_hint : s_line);
          ++laps_done;
        } else {
          run_start_t = *tc;
        }
        lap_start_t = *tc;
        lap_start_s = s_hint;
      }
      if (laps_done >= laps_target) {
        racing_done = true;
        driver.request_stop();
      }
    }
    if (sc.discipline == Discipline::skidpad) skidpad.add_heading_change(angle_diff(now.pose.yaw, before.pose.yaw));

    // Cones and track limits.
    const int hits = contact.update(now.pose);
    if (hits > 0) {
      res.doo_total += hits;
      doo_lap += hits;
    }
    const PathProjection proj = path.project(p1, s_hint);
    s_hint = proj.s_m;
    const double half = proj.lateral_m >= 0.0 ? path.width_left_at(proj.s_m) : path.width_right_at(proj.s_m);
    const double err = std::abs(proj.lateral_m);
    if (!racing_done || lap_event) res.max_lateral_error_m = std::max(res.max_lateral_error_m, err);
    // Off course: all four wheels outside the lane (nearest wheel beyond the boundary).
    const bool out = std::isfinite(half) && err - 0.5 * opt.vehicle.track_width_m > half;
    if (out && !off_course) {
      ++res.off_course_total;
      ++oc_lap;
    }
    off_course = out;

    if (step % log_every == 0) {
      LogRow row{now.t_s, now.pose.x, now.pose.y, now.pose.yaw, now.velocity_mps.x(),
                 now.velocity_mps.y(), now.yaw_rate_radps, now.accel_mps2.x(), now.accel_mps2.y(),
                 cmd.steer_rad, cmd.force_N, now.steer_rad, car.applied_force_N(), proj.s_m,
                 proj.lateral_m, laps_done + 1, -1, nan, nan, nan, nan, 0, 0, 0, 0};
      if (sensors) {
        const SensorHealth& h = sensors->health();
        if (h.gnss_t_s >= 0.0 && now.t_s - h.gnss_t_s < 0.5) row.gnss_fix = h.gnss_fix == GnssFix::rtk ? 0 : 1;
        if (h.gnss_t_s >= 0.0) {
          row.gnss_x_m = h.gnss_position_m.x();
          row.gnss_y_m = h.gnss_position_m.y();
        }
        if (h.gss_t_s >= 0.0) row.gss_vx_mps = h.gss_vx_mps;
        if (h.imu_t_s >= 0.0) row.imu_yaw_rate_radps = h.imu_yaw_rate_radps;
        row.gss_ok = h.gss_t_s >= 0.0 && now.t_s - h.gss_t_s < 0.1;
        row.cones_seen = h.cones_seen;
        row.false_cones_seen = h.false_cones_seen;
        row.wrong_colour_seen = h.wrong_colour_seen;
      }
      res.log.push_back(row);
    }
    if (on_progress && now.t_s >= next_progress) {
      on_progress({now.t_s, laps_done, laps_target, now.velocity_mps.x()});
      next_progress += 1.0;
    }

    // End of the run.
    const double v = now.velocity_mps.x();
    if (racing_done && std::abs(v) < 0.05) {
      res.finished = true;
      break;
    }
    if (err > opt.lost_distance_m) {
      res.dnf = true;
      res.dnf_reason = "left the track (" + std::to_string(err) + " m from the centerline)";
      break;
    }
    if (!path.closed() && proj.s_m >= path.length_m() - 1e-6 && err > 0.5 && !res.finished) {
      res.dnf = true;
      res.dnf_reason = "ran past the end of the exit lane";
      break;
    }
    if (!racing_done && std::abs(v) < 0.2 && now.t_s > 5.0) {
      if (now.t_s - slow_since > opt.stuck_time_s) {
        res.dnf = true;
        res.dnf_reason = "stopped on track for " + std::to_string(opt.stuck_time_s) + " s";
        break;
      }
    } else {
      slow_since = now.t_s;
    }
    if (now.t_s > time_limit) {
      res.dnf = true;
      res.dnf_reason = "time limit of " + std::to_string(time_limit) + " s exceeded";
      break;
    }
  }
  res.sim_time_s = car.time_s();
  for (std::size_t i = 0; i < contact.cones().size(); ++i)
    if (contact.was_hit(i)) res.hit_cones.push_back(i);

  double penalties = res.doo_total * opt.doo_penalty_s + res.off_course_total * opt.off_course_penalty_s;
  if (sc.discipline == Discipline::skidpad) {
    res.skidpad = skidpad.result();
    res.time_s = res.skidpad.time_s;
    if (!res.skidpad.sequence_ok && !res.dnf) {
      res.dnf = true;
      res.dnf_reason = "skidpad sequence: " + res.skidpad.error;
    }
  } else {
    for (const auto& l : res.laps) res.time_s += l.time_s;
  }
  if (lap_event) {
    const double d = path.normalise(path.project(car.truth().pose.translation(), s_hint).s_m - sc.timing.front().s_m);
    res.stop_past_line_m = d > 0.5 * path.length_m() ? d - path.length_m() : d;
  }
  if (sc.discipline == Discipline::acceleration || sc.discipline == Discipline::skidpad) {
    // Stopped inside the exit lane: at rest, within the lane, before the path ends.
    const TruthSample end = car.truth();
    const PathProjection pe = path.project(end.pose.translation(), s_hint);
    const double half = pe.lateral_m >= 0.0 ? path.width_left_at(pe.s_m) : path.width_right_at(pe.s_m);
    res.stopped_in_exit_lane = res.finished && std::abs(pe.lateral_m) <= half &&
                               pe.s_m < path.length_m() - 1e-6 && pe.s_m > sc.timing.back().s_m;
    if (res.finished && !res.stopped_in_exit_lane && !res.dnf) {
      res.dnf = true;
      res.dnf_reason = "did not stop inside the exit lane";
    }
  }
  if (res.dnf) res.finished = false;
  res.penalised_time_s = res.time_s + penalties;
  return res;
}

}  // namespace fsd::sim
