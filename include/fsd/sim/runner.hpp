// SPDX-License-Identifier: MIT
#pragma once
// The closed-loop runner: the truth vehicle driven by any Driver through a
// scenario, scored by the FS rules. Deterministic: same scenario, options and
// driver give the same result and the same log, bit for bit.
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fsd/sim/cone_contact.hpp"
#include "fsd/sim/driver.hpp"
#include "fsd/sim/lap_timer.hpp"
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

namespace detail {

// The state of one run between physics steps: timekeeping, penalties, track limits and
// the log, so that run() only couples the car, the sensors and the driver.
class RunState {
 public:
  RunState(const Scenario& sc, const RunOptions& opt, RunResult& res)
      : sc_(sc), opt_(opt), path_(*sc.path), res_(res), contact_(world_cones(sc.track), opt.vehicle) {
    dt = 1.0 / opt.physics_rate_hz;
    control_every = std::lround(opt.physics_rate_hz / opt.control_rate_hz);
    log_every = std::max(1L, std::lround(opt.physics_rate_hz / opt.log_rate_hz));
    lap_event_ = sc.discipline == Discipline::trackdrive || sc.discipline == Discipline::autocross;
    laps_target_ = sc.discipline == Discipline::trackdrive ? opt.laps
                   : sc.discipline == Discipline::autocross ? 1
                   : sc.discipline == Discipline::skidpad ? 4 : 1;
    const double bound_total = lap_event_ ? sc.profile.flying_lap_s * laps_target_
                                          : detail::profile_time(sc.profile.speed_mps, path_.spacing_m(), false);
    time_limit_ = opt.time_limit_s > 0.0 ? opt.time_limit_s : 3.0 * bound_total + 60.0;
    for (const auto& t : sc.timing) lines_.emplace_back(t.line, t.forward, 1.0);
    res.log.reserve(static_cast<std::size_t>(time_limit_ * opt.log_rate_hz) + 16);
    s_hint_ = path_.project(sc.track.start.translation()).s_m;
    s_start_ = s_hint_;
  }

  double dt = 0.0;         ///< physics step
  long control_every = 1;  ///< physics steps per driver step
  long log_every = 1;      ///< physics steps per log row

  /// Timekeeping lines crossed by the step before -> now; true when the last lap has just
  /// been completed (the driver must then be told to stop).
  bool timekeeping(const TruthSample& before, const TruthSample& now) {
    const Eigen::Vector2d p0 = before.pose.translation(), p1 = now.pose.translation();
    bool stop = false;
    for (std::size_t k = 0; k < lines_.size(); ++k) {
      const auto tc = lines_[k].update(p0, before.t_s, p1, now.t_s);
      if (!tc || racing_done_) continue;
      const double s_line = sc_.timing[k].s_m;
      if (sc_.discipline == Discipline::acceleration) {
        if (k == 0 && run_start_t_ < 0.0) {
          run_start_t_ = lap_start_t_ = *tc;
        } else if (k == 1 && run_start_t_ >= 0.0) {
          close_lap(*tc, s_line);
          laps_done_ = 1;
        }
      } else {
        if (sc_.discipline == Discipline::skidpad) skidpad_.crossing(*tc);
        if (lap_start_t_ >= 0.0) {
          close_lap(*tc, sc_.discipline == Discipline::skidpad ? s_hint_ : s_line);
          ++laps_done_;
        } else {
          run_start_t_ = *tc;
        }
        lap_start_t_ = *tc;
        lap_start_s_ = s_hint_;
      }
      if (laps_done_ >= laps_target_) {
        racing_done_ = true;
        stop = true;
      }
    }
    if (sc_.discipline == Discipline::skidpad) skidpad_.add_heading_change(angle_diff(now.pose.yaw, before.pose.yaw));
    return stop;
  }

  /// Cones hit and track limits after the step; returns the car's projection on the path.
  PathProjection track_limits(const TruthSample& now) {
    const int hits = contact_.update(now.pose);
    if (hits > 0) {
      res_.doo_total += hits;
      doo_lap_ += hits;
    }
    const PathProjection proj = path_.project(now.pose.translation(), s_hint_);
    s_hint_ = proj.s_m;
    const double half = proj.lateral_m >= 0.0 ? path_.width_left_at(proj.s_m) : path_.width_right_at(proj.s_m);
    const double err = std::abs(proj.lateral_m);
    if (!racing_done_ || lap_event_) res_.max_lateral_error_m = std::max(res_.max_lateral_error_m, err);
    // Off course: all four wheels outside the lane (nearest wheel beyond the boundary).
    const bool out = std::isfinite(half) && err - 0.5 * opt_.vehicle.track_width_m > half;
    if (out && !off_course_) {
      ++res_.off_course_total;
      ++oc_lap_;
    }
    off_course_ = out;
    return proj;
  }

  /// One log row: the truth, the command and the latest sensor values.
  void log(const TruthSample& now, const VehicleCommand& cmd, double applied_force_N,
           const PathProjection& proj, const SensorSuite* sensors) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    LogRow row{now.t_s, now.pose.x, now.pose.y, now.pose.yaw, now.velocity_mps.x(),
               now.velocity_mps.y(), now.yaw_rate_radps, now.accel_mps2.x(), now.accel_mps2.y(),
               cmd.steer_rad, cmd.force_N, now.steer_rad, applied_force_N, proj.s_m,
               proj.lateral_m, laps_done_ + 1, -1, nan, nan, nan, nan, 0, 0, 0, 0};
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
    res_.log.push_back(row);
  }

  /// Progress report once per simulated second.
  void progress(const TruthSample& now, const std::function<void(const Progress&)>& on_progress) {
    if (on_progress && now.t_s >= next_progress_) {
      on_progress({now.t_s, laps_done_, laps_target_, now.velocity_mps.x()});
      next_progress_ += 1.0;
    }
  }

  /// Is the run over after this step: at rest after the last lap, or a DNF (lost, past
  /// the end of the exit lane, stuck, out of time)?
  bool over(const TruthSample& now, const PathProjection& proj) {
    const double err = std::abs(proj.lateral_m);
    const double v = now.velocity_mps.x();
    if (racing_done_ && std::abs(v) < 0.05) {
      res_.finished = true;
      return true;
    }
    if (err > opt_.lost_distance_m)
      return dnf("left the track (" + std::to_string(err) + " m from the centerline)");
    if (!path_.closed() && proj.s_m >= path_.length_m() - 1e-6 && err > 0.5 && !res_.finished)
      return dnf("ran past the end of the exit lane");
    if (!racing_done_ && std::abs(v) < 0.2 && now.t_s > 5.0) {
      if (now.t_s - slow_since_ > opt_.stuck_time_s)
        return dnf("stopped on track for " + std::to_string(opt_.stuck_time_s) + " s");
    } else {
      slow_since_ = now.t_s;
    }
    if (now.t_s > time_limit_) return dnf("time limit of " + std::to_string(time_limit_) + " s exceeded");
    return false;
  }

  /// The discipline's score once the run is over; `end` is the car's final truth.
  void score(const TruthSample& end, double sim_time_s) {
    res_.sim_time_s = sim_time_s;
    for (std::size_t i = 0; i < contact_.cones().size(); ++i)
      if (contact_.was_hit(i)) res_.hit_cones.push_back(i);
    double penalties = res_.doo_total * opt_.doo_penalty_s + res_.off_course_total * opt_.off_course_penalty_s;
    if (sc_.discipline == Discipline::skidpad) {
      res_.skidpad = skidpad_.result();
      res_.time_s = res_.skidpad.time_s;
      if (!res_.skidpad.sequence_ok && !res_.dnf) {
        res_.dnf = true;
        res_.dnf_reason = "skidpad sequence: " + res_.skidpad.error;
      }
    } else {
      for (const auto& l : res_.laps) res_.time_s += l.time_s;
    }
    if (lap_event_) {
      const double d = path_.normalise(path_.project(end.pose.translation(), s_hint_).s_m - sc_.timing.front().s_m);
      res_.stop_past_line_m = d > 0.5 * path_.length_m() ? d - path_.length_m() : d;
    }
    if (sc_.discipline == Discipline::acceleration || sc_.discipline == Discipline::skidpad) score_exit_lane(end);
    if (res_.dnf) res_.finished = false;
    res_.penalised_time_s = res_.time_s + penalties;
  }

 private:
  bool dnf(std::string why) {
    res_.dnf = true;
    res_.dnf_reason = std::move(why);
    return true;
  }

  // Acceleration and skidpad are scored only when the car brakes to rest inside the marked
  // exit lane after the last timing line (the rules' stop area): within its width and before
  // its end, where the marked area stops.
  void score_exit_lane(const TruthSample& end) {
    const PathProjection pe = path_.project(end.pose.translation(), s_hint_);
    const double half = pe.lateral_m >= 0.0 ? path_.width_left_at(pe.s_m) : path_.width_right_at(pe.s_m);
    res_.stopped_in_exit_lane = res_.finished && std::abs(pe.lateral_m) <= half &&
                                pe.s_m < path_.length_m() - 1e-6 && pe.s_m > sc_.timing.back().s_m;
    if (res_.finished && !res_.stopped_in_exit_lane && !res_.dnf) {
      res_.dnf = true;
      res_.dnf_reason = "did not stop inside the exit lane";
    }
  }

  double lap_bound(double s0, double s1) const {
    if (lap_event_) return sc_.profile.flying_lap_s;
    // Open paths: QSS time over the lap's stretch of the path (from a standing
    // start for acceleration).
    double t = 0.0;
    const auto& v = sc_.discipline == Discipline::acceleration ? sc_.profile.standing_speed_mps
                                                               : sc_.profile.speed_mps;
    for (std::size_t i = static_cast<std::size_t>(s0 / path_.spacing_m());
         i + 1 < v.size() && path_.s_of(i) < s1; ++i)
      t += 2.0 * path_.spacing_m() / std::max(v[i] + v[i + 1], 1e-3);
    return t;
  }

  void close_lap(double t, double s) {
    LapResult lap;
    lap.time_s = t - lap_start_t_;
    lap.bound_s = lap_bound(lap_start_s_, s);
    lap.ratio = lap.bound_s > 0.0 ? lap.time_s / lap.bound_s : 0.0;
    if (lap_event_ && res_.laps.empty()) {
      lap.standing_bound_s = qss_time_from_rest(path_, sc_.profile, opt_.vehicle, s_start_, lap_start_s_, path_.length_m());
      lap.standing_ratio = lap.standing_bound_s > 0.0 ? lap.time_s / lap.standing_bound_s : 0.0;
    }
    lap.doo = doo_lap_;
    lap.off_course = oc_lap_;
    res_.laps.push_back(lap);
    doo_lap_ = oc_lap_ = 0;
  }

  const Scenario& sc_;
  const RunOptions& opt_;
  const ReferencePath& path_;
  RunResult& res_;
  ConeContact contact_;
  std::vector<LineCrossingDetector> lines_;
  SkidpadScorer skidpad_;
  bool lap_event_ = false;
  int laps_target_ = 1;
  double time_limit_ = 0.0;
  double s_hint_ = 0.0;
  double s_start_ = 0.0;  // the car starts at rest here
  double lap_start_t_ = -1.0, lap_start_s_ = 0.0, run_start_t_ = -1.0;
  int doo_lap_ = 0, oc_lap_ = 0, laps_done_ = 0;
  bool off_course_ = false, racing_done_ = false;
  double slow_since_ = 0.0;
  double next_progress_ = 0.0;
};

}  // namespace detail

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
  auto created = TruthVehicle::create(opt.vehicle, sc.track.start);
  if (!created) return refuse(created.error().message());
  TruthVehicle& car = *created;
  detail::RunState state(sc, opt, res);
  std::optional<SensorSuite> sensors;
  if (opt.simulate_sensors) {
    auto suite = SensorSuite::create(opt.sensors, world_cones(sc.track), opt.seed);
    if (!suite) return refuse(suite.error().message());
    sensors.emplace(std::move(*suite));
  }
  SensorFrame frame;
  VehicleCommand cmd;
  for (long step = 0;; ++step) {
    const TruthSample before = car.truth();
    if (sensors) sensors->poll(before);
    if (step % state.control_every == 0) {
      DriverInput in;
      in.t_s = before.t_s;
      in.truth = before;
      if (sensors) {
        sensors->deliver(before.t_s, frame);
        in.sensors = &frame;
      }
      cmd = driver.step(in);
    }
    car.step(cmd, state.dt);
    const TruthSample now = car.truth();
    if (state.timekeeping(before, now)) driver.request_stop();
    const PathProjection proj = state.track_limits(now);
    if (step % state.log_every == 0)
      state.log(now, cmd, car.applied_force_N(), proj, sensors ? &*sensors : nullptr);
    state.progress(now, on_progress);
    if (state.over(now, proj)) break;
  }
  state.score(car.truth(), car.time_s());
  return res;
}

}  // namespace fsd::sim
