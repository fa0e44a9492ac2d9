// SPDX-License-Identifier: MIT
// AutonomousSystem's member functions: the orchestration of the stack's parts (the data
// flow is in the header's comment).
#include "fsd/mission/autonomous_system.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace fsd::mission {

Expected<AutonomousSystem> AutonomousSystem::create(const AutonomousSystemOptions& o) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "AutonomousSystem: " + why);
  planning::GateTreeCapacity cap;
  cap.max_cones = o.max_cones;
  auto planner = planning::GateTreePlanner::create(o.planner, cap);
  if (!planner) return planner.error();
  const std::size_t max_points = std::max(o.planner.max_path_gates, o.planner.one_boundary.max_cones) + 2;
  auto tracker = control::MappingLapTracker::create(o.vehicle, o.mapping, max_points);
  if (!tracker) return tracker.error();
  auto slam = slam::FastSlam::create(o.slam);
  if (!slam) return slam.error();
  return AutonomousSystem(o, std::move(*planner), std::move(*tracker), std::move(*slam));
}

AutonomousSystem::AutonomousSystem(const AutonomousSystemOptions& o, planning::GateTreePlanner planner,
                                   control::MappingLapTracker tracker, slam::FastSlam slam)
    : o_(o),
      ekf_(o.ekf),
      slam_(std::make_unique<slam::FastSlam>(std::move(slam))),
      planner_(std::move(planner)),
      tracker_(std::move(tracker)),
      as_(o.as),
      supervisor_(o.supervisor),
      degraded_(o.degraded),
      lap_counter_(o.laps),
      paths_(o.mission, o.paths),
      racing_(o.racing) {
  slam_->reserve_map(o.max_cones);
  map_.reserve(o.max_cones);
  local_.reserve(o.max_cones);
  path_.reserve(std::max(o.planner.max_path_gates, o.planner.one_boundary.max_cones) + 2);
  centerline_.reserve(o.max_cones);
}

StackOutput AutonomousSystem::step(const StackInput& in) noexcept {
  estimation::VehicleEstimate e;
  const bool have_estimate = estimate(in, e);
  const AsInputs as = as_inputs(in, have_estimate, e);
  StackOutput out;
  out.as = as_.step(as);
  if (out.as.may_move && phase_ == StackPhase::waiting) try_start(in.t_s, have_estimate, e);
  if (have_estimate && phase_ != StackPhase::waiting) track(in, e, as.standstill);

  double steer = in.steer_rad, force = 0.0;
  if (out.as.may_move && have_estimate) {
    drive(in, e, steer, force);
  } else if (phase_ != StackPhase::waiting) {
    force = -vehicle().max_brake_force_N;
    // The EBS test's stop is the EBS's: at standstill the test is over.
    if (ebs_triggered_ && phase_ == StackPhase::stopping && as.standstill) {
      phase_ = StackPhase::stopped;
      say("EBS test: stopped by the EBS");
    }
  }
  out.steer_rad = steer;
  out.force_N = force;
  out.phase = phase_;
  out.fault = supervisor_.fault();
  out.reason = reason_;
  out.pose = pose_;
  out.laps = laps_;
  t_last_step_ = in.t_s;
  return out;
}

/// The EKF on the new samples; true when it has an estimate at in.t_s. While the car
/// waits on the start line the EKF starts from the first GNSS pose with zero speed, and
/// the path missions average their start pose.
bool AutonomousSystem::estimate(const StackInput& in, estimation::VehicleEstimate& e) noexcept {
  const Clock::time_point t0 = Clock::now();
  if (!ekf_.initialized()) {
    GnssPosePairer first;
    for (const auto& s : in.samples)
      if (const auto p = first.add(s)) {
        (void)ekf_.initialize(p->pose(), p->t_s, 0.0);
        break;
      }
  }
  for (const auto& s : in.samples) {
    (void)ekf_.process(s);
    degraded_.observe(s);
  }
  const bool have_estimate = ekf_.extrapolate(in.t_s, e) && e.initialized;
  const bool finite_estimate = !have_estimate || e.x.allFinite();
  timings_.ekf.record(seconds_since(t0), !finite_estimate || (!have_estimate && phase_ != StackPhase::waiting));
  if (phase_ == StackPhase::waiting)
    for (const auto& s : in.samples) start_average_.add(s);
  if (!finite_estimate) fault(StackFault::estimator_invalid, "the EKF state is not finite");
  return have_estimate;
}

/// A fault ends in the EBS once the car is stopped (or when the stack cannot tell); the
/// EBS test triggers it at speed (and keeps it triggered: the state is latched).
AsInputs AutonomousSystem::as_inputs(const StackInput& in, bool have_estimate,
                                            const estimation::VehicleEstimate& e) const noexcept {
  AsInputs as = in.as;
  as.t_s = in.t_s;
  as.standstill = have_estimate && std::abs(e.vx_mps()) < o_.standstill_mps;
  const bool faulted = supervisor_.fault() != StackFault::none;
  as.mission_finished = phase_ == StackPhase::stopped && !faulted;
  as.emergency = as.emergency || ebs_triggered_ ||
                 (faulted && phase_ == StackPhase::stopped && (as.standstill || !have_estimate));
  return as;
}

/// Lap missions and inspection start at once; path missions once the GNSS poses span
/// start_average_s (or, while GNSS poses come too slowly, start_wait_extra_s later).
void AutonomousSystem::try_start(double t, bool have_estimate, const estimation::VehicleEstimate& e) noexcept {
  if (t_go_ < 0.0) t_go_ = t;
  if (!have_estimate) {
    if (t - t_go_ > o_.supervisor.estimator_timeout_s)
      fault(StackFault::estimator_invalid, "the EKF is not initialised estimator_timeout_s after the car may move");
    return;
  }
  const bool path_mission =
      o_.mission.path == PathSource::acceleration_path || o_.mission.path == PathSource::skidpad_path;
  if (path_mission) {
    if (start_average_.count() == 0) return;
    const double need = o_.paths.start_average_s;
    if (!(start_average_.span_s() >= need - 1e-9 || t - t_go_ > need + o_.paths.start_wait_extra_s)) return;
  }
  start(e, t);
}

void AutonomousSystem::start(const estimation::VehicleEstimate& e, double t) noexcept {
  (void)slam_->reset(e.pose());
  aligner_.start(t);
  t_start_ = t;
  start_pose_ = e.pose();
  supervisor_.restart_progress({start_pose_.x, start_pose_.y}, t);  // the no-progress clock starts with the mission
  lap_counter_.start(fallback_finish_line(start_pose_, o_.laps.finish_line), {start_pose_.x, start_pose_.y});
  phase_ = StackPhase::mapping;
  say("mapping lap");
  last_path_t_ = t;
  if (o_.mission.path == PathSource::acceleration_path || o_.mission.path == PathSource::skidpad_path)
    start_pose_ = start_average_.mean();
  if (o_.mission.path == PathSource::none) {
    phase_ = StackPhase::inspecting;
    say("inspection: steering sweep and drivetrain spin");
  } else if (o_.mission.path != PathSource::gate_tree) {
    start_mission_path();
  }
}

/// One-time set-up at the start (allocates): the path in the start-pose frame and the MPC
/// on its spline.
void AutonomousSystem::start_mission_path() noexcept {
  if (!paths_.start(start_pose_).ok()) {
    fault(StackFault::no_path, "the hard-coded mission path could not be built");
    return;
  }
  if (!racing_.start(o_.vehicle, o_.mpc, paths_.path()->spline).ok()) {
    fault(StackFault::mpc_failed, "the MPC could not be created on the mission path");
    return;
  }
  phase_ = StackPhase::racing;
  say(racing_reason());
}

const char* AutonomousSystem::racing_reason() const noexcept {
  switch (o_.mission.path) {
    case PathSource::acceleration_path: return "driving the hard-coded acceleration path";
    case PathSource::skidpad_path: return "driving the hard-coded skidpad path";
    default: return "racing on the frozen map";
  }
}

/// Pose, laps or mission progress, supervision and degraded sensors, once the car started.
void AutonomousSystem::track(const StackInput& in, const estimation::VehicleEstimate& e,
                                    bool standstill) noexcept {
  aligner_.record_velocity(in.t_s, e);
  for (const auto& s : in.samples) aligner_.add_gnss(s);
  for (const auto& f : in.cone_frames) update_slam(f);
  pose_ = aligner_.current_pose(*slam_, e);
  if (!std::isfinite(pose_.x) || !std::isfinite(pose_.y) || !std::isfinite(pose_.yaw))
    fault(StackFault::slam_diverged, "the SLAM pose is not finite");
  if (o_.mission.path == PathSource::gate_tree) {
    if (lap_counter_.update({pose_.x, pose_.y})) {
      laps_ = lap_counter_.laps();
      on_lap();
    }
  } else {
    follow_mission(in.t_s, e, standstill);
  }
  const bool driving = phase_ == StackPhase::mapping || phase_ == StackPhase::racing;
  if (supervisor_.stalled(driving, {e.pose().x, e.pose().y}, in.t_s))
    fault(StackFault::no_progress, "no progress: the car covered less than stall_distance_m in stall_timeout_s");
  degrade(in.t_s, e);
}

void AutonomousSystem::update_slam(const ConeFrame& f) noexcept {
  const Clock::time_point t0 = Clock::now();
  const auto r = aligner_.update(*slam_, f);
  if (!r) return;
  timings_.slam.record(seconds_since(t0), r->weights_reset || r->kidnap_alarm);
  if (r->kidnap_alarm && !r->relocalised) fault(StackFault::slam_diverged, "kidnap alarm: the map does not match");
}

/// Progress along the mission path -> laps and the monitor's decision: brake in the exit
/// lane, or trigger the EBS (EBS test). Inspection: its time.
void AutonomousSystem::follow_mission(double t, const estimation::VehicleEstimate& e, bool standstill) noexcept {
  const MissionPathRunner::Update u = paths_.update(t - t_start_, pose_, e.vx_mps(), standstill);
  laps_ = u.laps;
  if (u.request == MissionRequest::race || supervisor_.fault() != StackFault::none) return;
  if (phase_ != StackPhase::racing && phase_ != StackPhase::inspecting) return;
  if (u.request == MissionRequest::trigger_ebs) {
    ebs_triggered_ = true;
    phase_ = StackPhase::stopping;
    say("EBS test: test speed reached, EBS triggered");
  } else if (phase_ == StackPhase::inspecting) {
    phase_ = StackPhase::stopped;
    say("mission finished: inspection done");
  } else {
    phase_ = StackPhase::stopping;
    say(o_.mission.path == PathSource::skidpad_path ? "skidpad done: braking in the exit lane"
                                                    : "finish line passed: braking in the exit lane");
  }
}

/// Lost GNSS / GSS: speed limit, FastSLAM's motion noise, and the reason shown.
void AutonomousSystem::degrade(double t, const estimation::VehicleEstimate& e) noexcept {
  const bool mapping = phase_ == StackPhase::mapping, racing = phase_ == StackPhase::racing;
  degraded_.update(t, e.vx_mps(), t - t_last_step_, mapping);
  const bool building_map = mapping && (o_.mission.slam == SlamMode::mapping ||
                                        o_.mission.slam == SlamMode::mapping_then_localisation);
  slam_->set_motion_noise_scale(degraded_.slam_noise_scale(racing, mapping, building_map));
  if (supervisor_.fault() != StackFault::none || !(mapping || racing)) return;
  if (degraded_.mode() != DegradedMode::none) {
    reason_ = to_reason(degraded_.mode());
    shown_degraded_ = degraded_.mode();
  } else if (shown_degraded_ != DegradedMode::none) {
    say(racing ? racing_reason() : "mapping lap");
  }
}

void AutonomousSystem::on_lap() noexcept {
  if (laps_ >= o_.mission.laps) {
    if (phase_ == StackPhase::mapping || phase_ == StackPhase::racing) {
      phase_ = StackPhase::stopping;
      say("mission laps done: braking to a standstill");
    }
    return;
  }
  if (laps_ == 1 && phase_ == StackPhase::mapping && o_.mission.slam == SlamMode::mapping_then_localisation)
    start_racing();
}

/// One-time set-up (allocates): freeze, plan the closed centerline, build the MPC.
void AutonomousSystem::start_racing() noexcept {
  slam_->freeze_map();
  slam_->copy_best_map(map_);
  if (!o_.plan_on_colourless_cones) drop_unrecognised_cones(map_);
  const Clock::time_point t0 = Clock::now();
  const auto r = planner_.search(map_, start_pose_);
  timings_.planning.record(seconds_since(t0), !r.closed());
  if (!r.closed()) {
    fault(StackFault::map_not_closed, "the full-map centerline does not close");
    return;
  }
  closed_loop_points(r.path, centerline_);
  auto spline = planning::CenterlineSpline::fit(centerline_, true);
  if (!spline) {
    fault(StackFault::map_not_closed, "the full-map centerline has no spline");
    return;
  }
  spline_.emplace(std::move(*spline));
  std::optional<planning::GatePathBoundaries> cones;  // the lane from the cones, only when asked for
  if (o_.racing.lane_from_cones) cones = planning::gate_path_boundaries(r.path, planner_.gates(), map_);
  if (!racing_.start(o_.vehicle, o_.mpc, *spline_, cones ? &*cones : nullptr).ok()) {
    fault(StackFault::mpc_failed, "the MPC could not be created on the map's centerline");
    return;
  }
  phase_ = StackPhase::racing;
  say("racing on the frozen map");
}

/// The loop of a closed search: it may close at the start or at one of the first
/// `closing_gates` gates; in the latter case the points before that gate (the start pose
/// behind the line, say) are not part of the loop, and the closing point repeats the gate.
/// Either way the loop is returned without the repeated point (a doubled or backward seam
/// makes the periodic spline overshoot right where the MPC looks ahead).
void AutonomousSystem::closed_loop_points(std::span<const planning::PathPoint> path,
                                                 std::vector<Eigen::Vector2d>& out) const {
  out.clear();
  const std::size_t n = path.size();
  std::size_t first = 0;
  for (std::size_t q = 1; q <= o_.planner.closing_gates && q + 2 < n; ++q)
    if (path[n - 1].gate >= 0 && path[q].gate == path[n - 1].gate) first = q;
  for (std::size_t i = first; i < n; ++i) out.push_back(path[i].position);
  if (out.size() > 3 && (out.back() - out.front()).norm() < o_.planner.close_radius_m) out.pop_back();
}

void AutonomousSystem::drive(const StackInput& in, const estimation::VehicleEstimate& e, double& steer,
                                    double& force) noexcept {
  switch (phase_) {
    case StackPhase::mapping: drive_mapping(in.t_s, e, steer, force); break;
    case StackPhase::racing: drive_racing(in, e, steer, force); break;
    case StackPhase::stopping: drive_stopping(in, e, steer, force); break;
    case StackPhase::stopped: brake(e, force); break;
    case StackPhase::inspecting: {
      const InspectionCommand c = inspection_command(o_.inspection, vehicle(), in.t_s - t_start_);
      steer = c.steer_rad;
      force = c.force_N;
      break;
    }
    case StackPhase::waiting: break;
  }
}

/// End of the mission: the MPC brakes itself under a speed limit just below the measured
/// speed; after the last lap not before the car is stop_past_line_m past the line. A
/// fault, or the mapping lap: steer as before (the failed MPC's last command, or the
/// tracker) and brake at the supervisor's deceleration.
void AutonomousSystem::drive_stopping(const StackInput& in, const estimation::VehicleEstimate& e, double& steer,
                                      double& force) noexcept {
  const bool faulted = supervisor_.fault() != StackFault::none;
  const bool short_of_stop = !faulted && o_.mission.path == PathSource::gate_tree &&
                             lap_counter_.distance_since_lap_m() < o_.laps.stop_past_line_m;
  if (racing_.active() && !faulted) {
    drive_racing(in, e, steer, force, short_of_stop ? o_.laps.stop_creep_mps : 0.0);
    if (e.vx_mps() < o_.brake_below_mps && !short_of_stop) brake(e, force);
    return;
  }
  if (racing_.active()) steer = racing_.steer_rad();
  else drive_mapping(in.t_s, e, steer, force, short_of_stop ? o_.laps.stop_creep_mps : DegradedSensors::kNoLimit);
  if (!short_of_stop) brake(e, force);
}

/// The timekeeping line from the big orange cones around the start, while the car is in
/// its first min_lap_distance_m (it has not come back to the line yet).
void AutonomousSystem::locate_finish_line() noexcept {
  if (o_.mission.path != PathSource::gate_tree || lap_counter_.laps() > 0 ||
      lap_counter_.distance_since_lap_m() >= o_.laps.min_lap_distance_m)
    return;
  if (const auto line = finish_line_from_cones(map_, start_pose_, o_.laps.finish_line)) lap_counter_.set_line(*line);
}

/// Mapping lap: the gate tree on the mapped cones around the car.
void AutonomousSystem::plan_local(double t) noexcept {
  const Clock::time_point t0 = Clock::now();
  slam_->copy_best_map(map_);
  if (!o_.plan_on_colourless_cones) drop_unrecognised_cones(map_);
  locate_finish_line();
  local_.clear();
  const Eigen::Vector2d p(pose_.x, pose_.y);
  for (const auto& c : map_)
    if ((c.position - p).norm() < o_.local_view_m && local_.size() < local_.capacity()) local_.push_back(c);
  const auto r = planner_.search(local_, pose_);
  const bool found = r.ok() && r.path.size() >= 3;
  if (found) {
    path_.clear();
    for (const auto& pp : r.path)
      if (path_.size() < path_.capacity()) path_.push_back(pp.position);
    tracker_.set_path(path_);
    last_path_t_ = t;
  }
  timings_.planning.record(seconds_since(t0), !found);
}

void AutonomousSystem::drive_mapping(double t, const estimation::VehicleEstimate& e, double& steer, double& force,
                                     double speed_limit_mps) noexcept {
  if (t >= next_plan_t_) {
    plan_local(t);
    next_plan_t_ = t + o_.planning_period_s;
  }
  if (t - last_path_t_ > o_.supervisor.path_timeout_s) {
    fault(StackFault::no_path, "no local path for path_timeout_s");
    return;  // the caller brakes (phase stopping)
  }
  const Clock::time_point t0 = Clock::now();
  const control::MappingLapTracker::Command c =
      tracker_.command(pose_, e.vx_mps(), std::min(speed_limit_mps, degraded_.speed_limit_mps()));
  timings_.control.record(seconds_since(t0));
  steer = c.steer_rad;
  force = c.force_N;
  // The MPC's force state starts from the last command when it takes over (the car drives
  // the mapping lap's force until then, not 0 N).
  racing_.hold(steer, force);
}

/// Racing (and path missions): the MPC on its spline, with the SLAM pose.
void AutonomousSystem::drive_racing(const StackInput& in, const estimation::VehicleEstimate& e, double& steer,
                                    double& force, double stop_floor_mps) noexcept {
  RacingMpc::Inputs x;
  x.t_s = in.t_s;
  x.pose = pose_;
  x.estimate = &e;
  x.steer_rad = in.steer_rad;
  x.speed_limit_mps = degraded_.speed_limit_mps();
  x.stopping = phase_ == StackPhase::stopping;
  x.stop_floor_mps = stop_floor_mps;
  x.racing = phase_ == StackPhase::racing;
  x.progress_time_s = supervisor_.progress_time_s();
  const RacingMpc::Tick tick = racing_.step(x);
  if (tick.solved) {
    timings_.control.record(tick.solve_s, !tick.usable);
    if (racing_.failures_in_row() >= o_.supervisor.mpc_failures_in_row)
      fault(StackFault::mpc_failed, "the MPC failed mpc_failures_in_row times in a row");
  }
  steer = racing_.steer_rad();
  force = racing_.force_N();
}

/// Constant deceleration to a standstill, then the brakes held; steering stays with the
/// controller.
void AutonomousSystem::brake(const estimation::VehicleEstimate& e, double& force) noexcept {
  const double v = std::max(0.0, e.vx_mps());
  if (phase_ == StackPhase::stopping && v < o_.standstill_mps) {
    phase_ = StackPhase::stopped;
    if (supervisor_.fault() == StackFault::none) say("mission finished: at standstill");
  }
  const VehicleParams& car = vehicle();
  force = v < o_.standstill_mps
              ? -car.max_brake_force_N
              : std::max(-car.max_brake_force_N,
                         -car.mass_kg * o_.supervisor.stop_decel_mps2 + resistance_force(car, v));
}

/// The first fault is the cause: the car stops (or never moves).
void AutonomousSystem::fault(StackFault f, const char* why) noexcept {
  if (!supervisor_.raise(f, why)) return;
  say(why);
  if (phase_ == StackPhase::waiting) phase_ = StackPhase::stopped;  // never moved
  else if (phase_ != StackPhase::stopped) phase_ = StackPhase::stopping;
}

}  // namespace fsd::mission
