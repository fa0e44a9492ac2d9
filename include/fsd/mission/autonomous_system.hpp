#pragma once
// AutonomousSystem: the one class that wires the stack for a mission: vehicle EKF ->
// FastSLAM -> planning -> control, under the AS state machine and a supervisor. No I/O,
// deterministic; the caller hands in the sensor samples and cone frames that arrived
// since the previous step (time-ordered) and sends the returned command.
//
// Data flow per step:
//   samples -> VehicleEkf (velocities, yaw rate; the pose from GNSS)
//   cone frames -> FastSLAM, propagated to each frame's capture time with the EKF's
//                  velocities (piecewise constant between control steps) and weighted by
//                  the GNSS pose when it arrives (paper: w_p)
//   mapping lap: every planning_period_s the gate tree runs on the SLAM map around the
//                car; a pure-pursuit tracker follows that local path at a curvature-
//                limited speed (the paper runs the MPC on the local path; see
//                docs/missions.md for why this first version does not)
//   lap 1 done:  the map is frozen, the gate tree plans the closed centerline of the
//                whole map, its spline goes to the MPC (created once, at that moment),
//                and FastSLAM localises on the frozen map for the remaining laps
//
// Missions with a hard-coded path (acceleration, skidpad, EBS test): at the start the
// path (fsd::planning::acceleration_path / skidpad_path) is placed in the start-pose
// frame and the MPC is created on it; FastSLAM maps with GNSS weights (the pose for
// control, as in the mapping lap); a MissionSequencer follows the progress and phase,
// the MissionMonitor decides the stop (exit lane) or the EBS trigger (EBS test: AS
// Emergency, the EBS brakes). Inspection drives nothing: a steering sweep and a small
// drive force (the car is on jacks) for duration_s, then AS Finished.
//
// Supervisor (fault -> safe stop: steering held, constant deceleration to standstill,
// then the EBS is triggered (AS Emergency); the fault and its reason are reported):
// estimator not initialised 1 s after the car may move, or non-finite; SLAM divergence (kidnap alarm in
// localisation or a non-finite pose); no local path for 2 s; MPC failing twice in a row;
// the full-map centerline not closing at the end of lap 1; no progress (the car covers
// less than 1 m in 5 s while it should drive: stuck, or held at standstill).
#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <cmath>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "fsd/control/lookahead_point.hpp"
#include "fsd/control/pure_pursuit.hpp"
#include "fsd/control/rti_solver.hpp"
#include "fsd/control/swept_path.hpp"
#include "fsd/core/angle.hpp"
#include "fsd/core/menger_curvature.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/estimation/vehicle_ekf.hpp"
#include "fsd/mission/as_state_machine.hpp"
#include "fsd/mission/mission.hpp"
#include "fsd/mission/module_timing.hpp"
#include "fsd/mission/stack_defaults.hpp"
#include "fsd/models/resistance.hpp"
#include "fsd/planning/centerline_spline.hpp"
#include "fsd/planning/gate_tree.hpp"
#include "fsd/planning/mission_paths.hpp"
#include "fsd/slam/fast_slam.hpp"

namespace fsd::mission {

enum class StackFault : std::uint8_t {
  none,
  estimator_invalid,   ///< the EKF is not initialised after Go or its state is not finite
  slam_diverged,       ///< kidnap alarm in localisation or a non-finite SLAM pose
  no_path,             ///< the local planner found no path for path_timeout_s (or no mission path)
  map_not_closed,      ///< after lap 1 the full-map centerline did not close
  mpc_failed,          ///< the MPC failed twice in a row
  no_progress,         ///< driving (mapping lap, racing) but not moving for stall_timeout_s
};

constexpr std::string_view to_string(StackFault f) noexcept {
  switch (f) {
    case StackFault::none: return "none";
    case StackFault::estimator_invalid: return "estimator_invalid";
    case StackFault::slam_diverged: return "slam_diverged";
    case StackFault::no_path: return "no_path";
    case StackFault::map_not_closed: return "map_not_closed";
    case StackFault::mpc_failed: return "mpc_failed";
    case StackFault::no_progress: return "no_progress";
  }
  return "invalid";
}

enum class StackPhase : std::uint8_t { waiting, mapping, racing, stopping, stopped, inspecting };

constexpr std::string_view to_string(StackPhase p) noexcept {
  switch (p) {
    case StackPhase::waiting: return "waiting";
    case StackPhase::mapping: return "mapping";
    case StackPhase::racing: return "racing";
    case StackPhase::stopping: return "stopping";
    case StackPhase::stopped: return "stopped";
    case StackPhase::inspecting: return "inspecting";
  }
  return "invalid";
}

struct AutonomousSystemOptions {
  MissionSpec mission = mission_spec(MissionKind::trackdrive);
  VehicleParams vehicle{};
  // The stack's tunings of the modules (stack_defaults.hpp; fsd-car's config starts from
  // the same).
  estimation::VehicleEkfOptions ekf = stack_ekf_options();
  slam::FastSlamOptions slam = stack_slam_options();
  planning::GateTreeOptions planner = stack_planner_options();
  control::MpcOptions mpc = stack_mpc_options();
  AsStateMachineOptions as{};
  double planning_period_s = 0.1;
  double local_view_m = 25.0;        ///< mapped cones within this of the car go to the local planner
  // Mapping lap: lap 1 <= 1.6 x the QSS bound needs these (11 m/s, 7 m/s^2 and 6 m/s^2
  // gave 1.9-2.0 x; FSG19 and generated 1-5 at 1.48-1.57 x, 0 DOO; docs/missions.md).
  double mapping_max_speed_mps = 16.0;
  double mapping_lateral_accel_mps2 = 11.0;  ///< curvature speed limit on the local path
  /// The car can stop within the local path at this (the path ends where the mapped cones
  /// end: on long straights this limits the mapping lap). 12 m/s^2 is ~0.8 of the tyres'
  /// braking limit; 10 left random 20's lap 1 at 1.60-1.63 x (230 runs: 1.55 x at most
  /// with 12, no cone more; docs/missions.md).
  double mapping_path_decel_mps2 = 12.0;
  /// Braking for each corner: every corner of the local path limits the speed to its
  /// curvature limit plus what braking at this over the path before it takes off (0: the
  /// tightest corner in view limits at once). 2 m/s^2 with the lag below and the
  /// interpolated lookahead point: autocross 0 DOO on all 23 tracks of the issue set, lap 1
  /// 1.41-1.62 x (1.43-1.75 x before); 3-4 m/s^2 knocked cones on comp_2021 (docs/missions.md).
  double mapping_curve_decel_mps2 = 2.0;
  /// The distance covered in this time is taken off each corner's braking distance: the
  /// P speed controller reaches its target about this late (without it, 4 m/s^2 knocked
  /// cones at corner entries on 3 of 23 tracks).
  double mapping_curve_lag_s = 0.5;
  /// Pure pursuit steers the rear axle onto control::swept_path of the local path, moved
  /// inward by this fraction of the inset that centres the car's swept band between the
  /// cones (the full inset is 0.32 m in comp_2021's hairpins). 0: the rear axle on the gate
  /// midpoints. comp_2021 autocross over 10 sensor seeds: 0 DOO at 0.5 and 0.7, 5 at 1
  /// (pure pursuit cuts the corner too: the apex cones), and ~30 at 0 (docs/missions.md).
  double mapping_swept_path_fraction = 0.7;
  double stop_decel_mps2 = 6.0;
  // Degraded sensors (no GNSS pose / no GSS sample for these times): the stack slows
  // down instead of stopping (a straight-line stop from racing speed leaves the track).
  // Racing laps localise on the frozen map, GNSS or not, so a GNSS loss alone slows the
  // mapping lap only: the sudden limit of 10 m/s from 24 m/s in racing braked the car off
  // the line (FSG19, 20 s outage: off course), while racing on at full speed finished with
  // 0 DOO. With the GSS lost as well the EKF's speed drifts (docs/missions.md).
  double gnss_lost_after_s = 0.5;
  double gss_lost_after_s = 0.3;
  double gnss_lost_speed_mps = 10.0;  ///< speed limit in the mapping lap while the GNSS pose is missing
  /// Racing without the GNSS pose: FastSLAM's motion noise times this
  /// (FastSlam::set_motion_noise_scale), so the cones alone can pull the pose back (FSG19,
  /// 20 s outage at racing speed: 2-3 m of drift and 9 cones hit at 1, <= 0.12 m and none
  /// at 10). Only then: with the GNSS, 10 made localisation on comp_2021's map (64
  /// duplicate cones) jump, and the car stopped in lap 6.
  double gnss_lost_slam_noise_scale = 10.0;
  /// Racing with the GNSS pose: FastSLAM's motion noise times this. At 1 the particle
  /// cloud is narrower than one step of the estimator's velocity error: it cannot follow
  /// the 2 cm RTK pose, the weights collapse (n_eff ~ 1) and the cones of the frozen map
  /// hold the pose (comp_2021, sensor seed 101 with the full swept path, lap 3: 0.4-0.8 m
  /// from the GNSS pose for 15 s, 26 cones hit). See docs/missions.md for the sweep that
  /// chose 3.
  double racing_slam_noise_scale = 3.0;
  /// The mapping lap with the GNSS pose (autocross, trackdrive lap 1): FastSLAM's motion
  /// noise times this, for the reason above. At 1 the mapping lap's pure pursuit at ~1.4 x
  /// the QSS bound outran the cloud too: on comp_2021 the pose was 0.1-0.25 m off the RTK
  /// pose in the corners, and each offset was mapped as a second row of cones (411 mapped
  /// for 316 true, 99 duplicates, map RMSE 0.28 m; 0.06 m and 1 duplicate at 3). The racing MPC
  /// then drove on that map and hit the true cones. With the GNSS lost in the mapping lap
  /// the noise stays at 1 (the cones are all that corrects it, and the GSS keeps the EKF's
  /// speed). See docs/missions.md.
  double mapping_slam_noise_scale = 3.0;
  double both_lost_speed_mps = 5.0;   ///< while GNSS and GSS are both missing
  /// The both-lost limit is approached at this deceleration, from the speed the car
  /// had when the sensors went: a step from 24 to 5 m/s made the MPC brake at the
  /// friction limit, the tyres slid and (no GSS) the speed estimate went with them.
  /// (The mapping lap's GNSS limit stays a step from at most 16 m/s: ramped, the car
  /// stayed faster while its map drifted, 2 DOO.)
  double degraded_decel_mps2 = 4.0;
  double path_timeout_s = 2.0;
  /// No progress: in the mapping lap and racing the car must cover stall_distance_m
  /// (the EKF's pose) within stall_timeout_s. Without this rule a car held at standstill
  /// waited for ever (comp_2021 at two sensor seeds: the racing MPC at full lock at a
  /// hairpin tip; docs/missions.md); a blocked drivetrain is the other case.
  double stall_timeout_s = 5.0;
  double stall_distance_m = 1.0;
  /// Racing: a car below 0.2 m/s that has not covered stall_distance_m for this long gets
  /// a cold-started MPC (cold_start_sqp_iterations from the initial guess, whose progress
  /// runs on at >= 1 m/s), again every this long while it stands; 0: never. The
  /// warm-started one-iteration solves kept the standstill plan (full lock, ~0 N) at a
  /// hairpin tip for as long as the car stood: comp_2021 stopped at 6 of 10 sensor seeds;
  /// with 1 or 2 restarts each all 10 drove on and finished (docs/missions.md).
  double mpc_restart_after_s = 1.0;
  double lap_min_distance_m = 50.0;  ///< a start-line crossing counts after this much driving
  // Hard-coded mission paths; their `origin` is ignored (set from the start pose). 2 m
  // point spacing, as the centerline the MPC is tested on (tests/control).
  planning::AccelerationOptions acceleration_path = [] {
    planning::AccelerationOptions a;
    a.spacing_m = 2.0;
    return a;
  }();
  planning::SkidpadOptions skidpad_path = [] {
    planning::SkidpadOptions k;
    k.spacing_m = 2.0;
    return k;
  }();
  // Path missions: the path's frame is the start pose, averaged over the GNSS poses of
  // this long at rest before the car moves (one heading sample, 0.2 deg sigma, put the
  // acceleration path 0.46 m beside the lane at the finish line on one sensor seed; the
  // lane leaves 0.66 m. 20 samples: 0.06 m at 1 sigma). The timing starts at the lines.
  double start_average_s = 1.0;
  // Inspection (the car on jacks): steering sine sweep, drive force to spin the wheels.
  double inspection_steer_fraction = 0.8;   ///< sweep amplitude / max steering angle
  double inspection_sweep_period_s = 5.0;
  double inspection_spin_force_N = 100.0;
  std::size_t max_cones = 1024;      ///< map capacity (cones per particle map)

  bool valid(std::string* why) const {
    auto fail = [&](const char* m) {
      if (why) *why = m;
      return false;
    };
    if (!validate(mission).ok()) return fail("mission spec invalid");
    if (mission.path == PathSource::acceleration_path && !acceleration_path.valid(why)) return false;
    if (mission.path == PathSource::skidpad_path) {
      if (!skidpad_path.valid(why)) return false;
      if (2 * skidpad_path.laps_per_side != mission.laps) return fail("skidpad_path.laps_per_side must be mission.laps / 2");
    }
    if (mission.path == PathSource::acceleration_path &&
        !(mission.finish_distance_m < acceleration_path.length_m + acceleration_path.braking_length_m))
      return fail("mission.finish_distance_m must lie on the acceleration path (length_m + braking_length_m)");
    if (mission.path == PathSource::gate_tree && mission.stop != StopRule::after_last_lap)
      return fail("a gate-tree mission (trackdrive, autocross) ends after its last lap");
    if ((mission.path == PathSource::none) != (mission.stop == StopRule::after_duration))
      return fail("a mission without a path (inspection) is the one that ends after duration_s");
    if (!(std::isfinite(inspection_steer_fraction) && inspection_steer_fraction >= 0.0 && inspection_steer_fraction <= 1.0))
      return fail("inspection_steer_fraction must be in [0, 1]");
    if (!(std::isfinite(inspection_spin_force_N) && inspection_spin_force_N >= 0.0 &&
          inspection_spin_force_N <= vehicle.max_drive_force_N))
      return fail("inspection_spin_force_N must be in [0, vehicle.max_drive_force_N]");
    if (!vehicle.valid(why) || !ekf.valid(why) || !slam.valid(why) || !planner.valid(why) || !mpc.valid(why))
      return false;
    auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!pos(planning_period_s) || !pos(local_view_m) || !pos(mapping_max_speed_mps) ||
        !pos(mapping_lateral_accel_mps2) || !pos(mapping_path_decel_mps2) || !pos(stop_decel_mps2) || !pos(path_timeout_s) ||
        !pos(lap_min_distance_m) || !pos(gnss_lost_after_s) || !pos(gss_lost_after_s) ||
        !pos(gnss_lost_speed_mps) || !pos(both_lost_speed_mps) || !pos(degraded_decel_mps2) ||
        !pos(inspection_sweep_period_s) || !pos(start_average_s) || !pos(stall_timeout_s) || !pos(stall_distance_m))
      return fail("periods, speeds, accelerations and distances must be finite and > 0");
    if (!(std::isfinite(mapping_curve_decel_mps2) && mapping_curve_decel_mps2 >= 0.0) ||
        !(std::isfinite(mapping_curve_lag_s) && mapping_curve_lag_s >= 0.0))
      return fail("mapping_curve_decel_mps2 and mapping_curve_lag_s must be finite and >= 0");
    if (!(std::isfinite(gnss_lost_slam_noise_scale) && gnss_lost_slam_noise_scale >= 1.0))
      return fail("gnss_lost_slam_noise_scale must be finite and >= 1");
    if (!(std::isfinite(racing_slam_noise_scale) && racing_slam_noise_scale >= 1.0))
      return fail("racing_slam_noise_scale must be finite and >= 1");
    if (!(std::isfinite(mapping_slam_noise_scale) && mapping_slam_noise_scale >= 1.0))
      return fail("mapping_slam_noise_scale must be finite and >= 1");
    if (!(std::isfinite(mapping_swept_path_fraction) && mapping_swept_path_fraction >= 0.0 &&
          mapping_swept_path_fraction <= 1.0))
      return fail("mapping_swept_path_fraction must be in [0, 1]");
    if (!(std::isfinite(mpc_restart_after_s) && mpc_restart_after_s >= 0.0))
      return fail("mpc_restart_after_s must be finite and >= 0 (0: never)");
    if (max_cones < 16 || max_cones > 100000) return fail("max_cones must be in [16, 100000]");
    return true;
  }
};

/// One cone frame: the cones seen at capture time t_s, in the vehicle frame.
struct ConeFrame {
  double t_s = 0.0;
  std::span<const slam::ConeObservation> cones;
};

struct StackInput {
  double t_s = 0.0;
  AsInputs as{};                                   ///< ASMS, EBS armed, Go, emergency (t_s is set here)
  std::span<const estimation::SensorSample> samples;  ///< arrived since the last step, time order
  std::span<const ConeFrame> cone_frames;         ///< arrived since the last step, capture-time order
  double steer_rad = 0.0;                          ///< measured steering angle
};

struct StackOutput {
  double steer_rad = 0.0;
  double force_N = 0.0;
  AsOutputs as{};
  StackPhase phase = StackPhase::waiting;
  StackFault fault = StackFault::none;
  const char* reason = "";   ///< why the phase/fault is what it is (static text)
  Pose2d pose{};             ///< the stack's pose (SLAM best particle)
  int laps = 0;              ///< start-line crossings counted by the stack
};

class AutonomousSystem {
 public:
  static Expected<AutonomousSystem> create(const AutonomousSystemOptions& o) {
    std::string why;
    if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "AutonomousSystem: " + why);
    planning::GateTreeCapacity cap;
    cap.max_cones = o.max_cones;
    auto planner = planning::GateTreePlanner::create(o.planner, cap);
    if (!planner) return planner.error();
    return AutonomousSystem(o, std::move(*planner));
  }

  StackOutput step(const StackInput& in) noexcept {
    StackOutput out;
    const Clock::time_point t_ekf = Clock::now();
    if (!ekf_.initialized()) initialise_ekf(in.samples);
    for (const auto& s : in.samples) {
      (void)ekf_.process(s);
      if (const auto* p = std::get_if<estimation::GnssPositionSample>(&s); p && std::isfinite(p->t_s))
        last_gnss_t_ = std::max(last_gnss_t_, p->t_s);
      else if (const auto* g = std::get_if<estimation::GssSample>(&s); g && std::isfinite(g->t_s))
        last_gss_t_ = std::max(last_gss_t_, g->t_s);
    }
    estimation::VehicleEstimate e;
    const bool have_estimate = ekf_.extrapolate(in.t_s, e) && e.initialized;
    const bool finite_estimate = !have_estimate || e.x.allFinite();
    timings_.ekf.record(seconds_since(t_ekf), !finite_estimate || (!have_estimate && phase_ != StackPhase::waiting));
    if (phase_ == StackPhase::waiting)
      for (const auto& s : in.samples) average_start_pose(s);
    if (!finite_estimate) fault(StackFault::estimator_invalid, "the EKF state is not finite");

    AsInputs as = in.as;
    as.t_s = in.t_s;
    as.standstill = have_estimate && std::abs(e.vx_mps()) < 0.05;
    as.mission_finished = phase_ == StackPhase::stopped && fault_ == StackFault::none;
    // A fault ends in the EBS once the car is stopped (or when the stack cannot tell);
    // the EBS test triggers it at speed (and keeps it triggered: the state is latched).
    as.emergency = as.emergency || ebs_triggered_ ||
                   (fault_ != StackFault::none && phase_ == StackPhase::stopped && (as.standstill || !have_estimate));
    out.as = as_.step(as);

    if (out.as.may_move && phase_ == StackPhase::waiting) {
      if (t_go_ < 0.0) t_go_ = in.t_s;
      if (have_estimate) {
        if (start_pose_averaged(in.t_s)) start(e, in.t_s);
      } else if (in.t_s - t_go_ > 1.0) fault(StackFault::estimator_invalid, "the EKF is not initialised 1 s after the car may move");
    }
    if (have_estimate && phase_ != StackPhase::waiting) {
      record_velocity(in.t_s, e);
      for (const auto& s : in.samples) remember_gnss(s);
      for (const auto& f : in.cone_frames) slam_update(f);
      pose_ = current_pose(e);
      if (!std::isfinite(pose_.x) || !std::isfinite(pose_.y) || !std::isfinite(pose_.yaw))
        fault(StackFault::slam_diverged, "the SLAM pose is not finite");
      if (o_.mission.path == PathSource::gate_tree) count_laps(e);
      else follow_mission(in.t_s, e, as.standstill);
      watch_progress(in.t_s, e);
      const bool gnss_lost = in.t_s - last_gnss_t_ > o_.gnss_lost_after_s;
      const bool gss_lost = in.t_s - last_gss_t_ > o_.gss_lost_after_s;
      const bool mapping = phase_ == StackPhase::mapping;
      slam_->set_motion_noise_scale(slam_noise_scale(gnss_lost, gss_lost));
      degraded_limit_ = gnss_lost && gss_lost ? ramp_down(o_.both_lost_speed_mps, e.vx_mps(), in.t_s - t_last_step_)
                        : gnss_lost && mapping ? o_.gnss_lost_speed_mps
                                               : kNoLimit;
      if (fault_ == StackFault::none && (mapping || phase_ == StackPhase::racing)) {
        if (gnss_lost)
          reason_ = gss_lost  ? "GNSS and GSS lost: slowed down"
                    : mapping ? "GNSS lost: slowed down"
                              : "GNSS lost: localising on the map";
        else if (reason_is_degraded()) reason_ = phase_ == StackPhase::racing ? racing_reason() : "mapping lap";
      }
    }

    double steer = in.steer_rad, force = 0.0;
    if (out.as.may_move && have_estimate) {
      switch (phase_) {
        case StackPhase::mapping: drive_mapping(in.t_s, e, steer, force); break;
        case StackPhase::racing: drive_racing(in, e, steer, force); break;
        case StackPhase::stopping:
          // End of the mission: the MPC brakes itself under a speed limit just below the
          // measured speed (a braking force forced on top of a racing plan knocks cones).
          // A fault, or the mapping lap: steer as before (the failed MPC's last command,
          // or the tracker) and brake at stop_decel_mps2.
          if (mpc_ && fault_ == StackFault::none) {
            drive_racing(in, e, steer, force);
            if (e.vx_mps() < 0.5) brake(e, steer, force);
          } else {
            if (mpc_) steer = steer_cmd_;
            else drive_mapping(in.t_s, e, steer, force);
            brake(e, steer, force);
          }
          break;
        case StackPhase::stopped: brake(e, steer, force); break;
        case StackPhase::inspecting: inspect(in.t_s, steer, force); break;
        case StackPhase::waiting: break;
      }
    } else if (phase_ != StackPhase::waiting) {
      force = -vehicle().max_brake_force_N;
      // The EBS test's stop is the EBS's: at standstill the test is over.
      if (ebs_triggered_ && phase_ == StackPhase::stopping && as.standstill) {
        phase_ = StackPhase::stopped;
        reason_ = "EBS test: stopped by the EBS";
      }
    }
    out.steer_rad = steer;
    out.force_N = force;
    out.phase = phase_;
    out.fault = fault_;
    out.reason = reason_;
    out.pose = pose_;
    out.laps = laps_;
    t_last_step_ = in.t_s;
    return out;
  }

  const estimation::VehicleEkf& ekf() const noexcept { return ekf_; }
  const slam::FastSlam& slam() const noexcept { return *slam_; }
  StackPhase phase() const noexcept { return phase_; }
  StackFault fault() const noexcept { return fault_; }
  /// The full-map centerline (after lap 1), else empty.
  const std::vector<Eigen::Vector2d>& centerline() const noexcept { return centerline_; }
  const std::optional<control::RtiMpcSolver>& mpc() const noexcept { return mpc_; }
  int mpc_failures() const noexcept { return mpc_failures_total_; }
  /// Cold starts of the racing MPC for a car held at a standstill (mpc_restart_after_s).
  int mpc_restarts() const noexcept { return mpc_restarts_; }
  /// The hard-coded mission path (acceleration, skidpad, EBS test) once started, else null.
  const planning::MissionPath* mission_path() const noexcept { return mission_path_.get(); }
  /// The mission path's phase at the stack's progress (finished without a mission path).
  planning::MissionPhase mission_phase() const noexcept {
    return sequencer_ ? sequencer_->state().phase : planning::MissionPhase::finished;
  }
  /// Per-module run time and failures since create() (fixed histograms: step() does not
  /// allocate to keep them). See ModuleTiming for what a call and a failure are.
  const StackTimings& timings() const noexcept { return timings_; }

 private:
  struct Velocity {
    double t, vx, vy, r;
    Pose2d ekf_pose;
  };
  struct GnssPose {
    double t, x, y, yaw, sigma_xy, sigma_yaw;
  };
  static constexpr std::size_t kVelocities = 256, kGnss = 32;
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t0) noexcept {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  AutonomousSystem(const AutonomousSystemOptions& o, planning::GateTreePlanner planner)
      : o_(o), ekf_(o.ekf), slam_(std::make_unique<slam::FastSlam>(o.slam)), planner_(std::move(planner)), as_(o.as) {
    slam_->reserve_map(o.max_cones);
    map_.reserve(o.max_cones);
    local_.reserve(o.max_cones);
    const std::size_t max_points = std::max(o.planner.max_path_gates, o.planner.one_boundary.max_cones) + 2;
    path_.reserve(max_points);
    steer_path_.reserve(max_points);
    centerline_.reserve(o.max_cones);
  }

  const VehicleParams& vehicle() const noexcept { return o_.vehicle; }

  /// The car waits at rest on the start line: the EKF starts from the first GNSS pose
  /// (a position and a heading with the same time stamp) with zero speed.
  void initialise_ekf(std::span<const estimation::SensorSample> samples) noexcept {
    const estimation::GnssPositionSample* p = nullptr;
    for (const auto& s : samples) {
      if (const auto* q = std::get_if<estimation::GnssPositionSample>(&s)) p = q;
      const auto* h = std::get_if<estimation::GnssHeadingSample>(&s);
      if (p && h && std::abs(p->t_s - h->t_s) < 1e-6) {
        (void)ekf_.initialize(Pose2d{p->position_m.x(), p->position_m.y(), h->yaw_rad}, h->t_s, 0.0);
        return;
      }
    }
  }

  /// Supervisor: while the car should drive (mapping lap, racing) it must cover
  /// stall_distance_m within stall_timeout_s; the clock restarts whenever it has, and
  /// in any other phase.
  void watch_progress(double t, const estimation::VehicleEstimate& e) noexcept {
    const Eigen::Vector2d p(e.pose().x, e.pose().y);
    if ((phase_ != StackPhase::mapping && phase_ != StackPhase::racing) || (p - progress_at_).norm() >= o_.stall_distance_m) {
      progress_at_ = p;
      progress_t_ = t;
    } else if (t - progress_t_ > o_.stall_timeout_s) {
      fault(StackFault::no_progress, "no progress: the car covered less than stall_distance_m in stall_timeout_s");
    }
  }

  void fault(StackFault f, const char* why) noexcept {
    if (fault_ != StackFault::none) return;  // the first fault is the cause
    fault_ = f;
    reason_ = why;
    if (phase_ == StackPhase::waiting) phase_ = StackPhase::stopped;  // never moved
    else if (phase_ != StackPhase::stopped) phase_ = StackPhase::stopping;
  }

  void start(const estimation::VehicleEstimate& e, double t) noexcept {
    (void)slam_->reset(e.pose());
    t_slam_ = t;
    t_start_ = t;
    start_pose_ = e.pose();
    last_pos_ = {start_pose_.x, start_pose_.y};
    progress_at_ = last_pos_;  // the no-progress clock starts with the mission
    progress_t_ = t;
    phase_ = StackPhase::mapping;
    reason_ = "mapping lap";
    last_path_t_ = t;
    if (o_.mission.path == PathSource::acceleration_path || o_.mission.path == PathSource::skidpad_path) {
      start_pose_ = Pose2d{avg_x_ / avg_n_, avg_y_ / avg_n_, std::atan2(avg_sin_, avg_cos_)};
      last_pos_ = {start_pose_.x, start_pose_.y};
    }
    if (o_.mission.path == PathSource::none) {
      phase_ = StackPhase::inspecting;
      reason_ = "inspection: steering sweep and drivetrain spin";
    } else if (o_.mission.path != PathSource::gate_tree) {
      start_mission_path();
    }
  }

  // --- Hard-coded mission paths (acceleration, skidpad, EBS test). ---
  /// GNSS poses (position + heading with one stamp) while waiting: sums for the mean.
  void average_start_pose(const estimation::SensorSample& s) noexcept {
    if (const auto* p = std::get_if<estimation::GnssPositionSample>(&s); p && p->position_m.allFinite()) {
      avg_pos_ = *p;
      avg_have_pos_ = true;
    } else if (const auto* h = std::get_if<estimation::GnssHeadingSample>(&s);
               h && avg_have_pos_ && std::isfinite(h->yaw_rad) && std::abs(avg_pos_.t_s - h->t_s) < 1e-6) {
      avg_x_ += avg_pos_.position_m.x();
      avg_y_ += avg_pos_.position_m.y();
      avg_sin_ += std::sin(h->yaw_rad);
      avg_cos_ += std::cos(h->yaw_rad);
      if (avg_n_++ == 0) avg_first_t_ = h->t_s;
      avg_last_t_ = h->t_s;
      avg_have_pos_ = false;
    }
  }
  /// Lap missions and inspection start at once; path missions once the GNSS poses span
  /// start_average_s (or, without GNSS poses coming, start_average_s + 1 s after Go).
  bool start_pose_averaged(double t) const noexcept {
    if (o_.mission.path != PathSource::acceleration_path && o_.mission.path != PathSource::skidpad_path) return true;
    if (avg_n_ == 0) return false;
    return avg_last_t_ - avg_first_t_ >= o_.start_average_s - 1e-9 || t - t_go_ > o_.start_average_s + 1.0;
  }
  const char* racing_reason() const noexcept {
    switch (o_.mission.path) {
      case PathSource::acceleration_path: return "driving the hard-coded acceleration path";
      case PathSource::skidpad_path: return "driving the hard-coded skidpad path";
      default: return "racing on the frozen map";
    }
  }
  /// One-time set-up at the start (allocates): the path in the start-pose frame (the car
  /// stands where the path begins: start_offset_m behind the start line, entry_length_m
  /// before the skidpad crossing) and the MPC on its spline.
  void start_mission_path() noexcept {
    const bool accel = o_.mission.path == PathSource::acceleration_path;
    const double ahead = accel ? o_.acceleration_path.start_offset_m : o_.skidpad_path.entry_length_m;
    const Pose2d origin{start_pose_.x + ahead * std::cos(start_pose_.yaw), start_pose_.y + ahead * std::sin(start_pose_.yaw),
                        start_pose_.yaw};
    auto path = [&] {
      if (accel) {
        planning::AccelerationOptions a = o_.acceleration_path;
        a.origin = origin;
        return planning::acceleration_path(a);
      }
      planning::SkidpadOptions k = o_.skidpad_path;
      k.origin = origin;
      return planning::skidpad_path(k);
    }();
    if (!path) {
      fault(StackFault::no_path, "the hard-coded mission path could not be built");
      return;
    }
    mission_path_ = std::make_unique<planning::MissionPath>(std::move(*path));
    sequencer_ = std::make_unique<planning::MissionSequencer>(*mission_path_);
    auto mpc = control::RtiMpcSolver::create(o_.vehicle, o_.mpc, mission_path_->spline);
    if (!mpc) {
      fault(StackFault::mpc_failed, "the MPC could not be created on the mission path");
      return;
    }
    mpc_.emplace(std::move(*mpc));
    phase_ = StackPhase::racing;
    reason_ = racing_reason();
  }
  /// Progress along the mission path -> laps (skidpad circles, the acceleration run) and
  /// the MissionMonitor's decision: brake in the exit lane, or trigger the EBS (EBS test).
  /// Inspection: its time.
  void follow_mission(double t, const estimation::VehicleEstimate& e, bool standstill) noexcept {
    MissionProgress p;
    p.t_s = t - t_start_;
    p.speed_mps = std::max(0.0, e.vx_mps());
    if (sequencer_) {
      const planning::MissionSequencer::State st = sequencer_->update(pose_);
      if (o_.mission.path == PathSource::acceleration_path) {
        p.distance_m = st.progress_m - o_.acceleration_path.start_offset_m;  // from the start line
        laps_ = p.distance_m >= o_.mission.finish_distance_m ? 1 : 0;
      } else {
        // Phases begun after the entry and the first circle = circles completed.
        int begun = 0;
        for (const planning::PhaseSpan& span : mission_path_->phases) begun += span.begin_m <= st.progress_m ? 1 : 0;
        laps_ = std::max(0, begun - 2);
      }
      p.laps_completed = laps_;
      p.path_finished = st.phase == planning::MissionPhase::exit || st.phase == planning::MissionPhase::finished;
    }
    const MissionRequest before = monitor_.request();
    const MissionRequest r = monitor_.update(p, standstill);
    if (before != MissionRequest::race || r == MissionRequest::race || fault_ != StackFault::none) return;
    if (phase_ != StackPhase::racing && phase_ != StackPhase::inspecting) return;
    if (r == MissionRequest::trigger_ebs) {
      ebs_triggered_ = true;
      phase_ = StackPhase::stopping;
      reason_ = "EBS test: test speed reached, EBS triggered";
    } else if (phase_ == StackPhase::inspecting) {
      phase_ = StackPhase::stopped;
      reason_ = "mission finished: inspection done";
    } else {
      phase_ = StackPhase::stopping;
      reason_ = o_.mission.path == PathSource::skidpad_path ? "skidpad done: braking in the exit lane"
                                                              : "finish line passed: braking in the exit lane";
    }
  }
  /// Inspection: a sine sweep of the steering and a constant drive force (wheel spin).
  void inspect(double t, double& steer, double& force) const noexcept {
    const double w = 2.0 * pi_v<double> / o_.inspection_sweep_period_s;
    steer = o_.inspection_steer_fraction * vehicle().max_steer_rad * std::sin(w * (t - t_start_));
    force = o_.inspection_spin_force_N;
  }

  // --- SLAM timing: the filter is propagated to each cone frame's capture time. ---
  void record_velocity(double t, const estimation::VehicleEstimate& e) noexcept {
    vel_[vel_head_ % kVelocities] = {t, e.vx_mps(), e.vy_mps(), e.yaw_rate_radps(), e.pose()};
    ++vel_head_;
  }
  /// The velocity in effect at time t: the first recorded sample at or after t.
  Velocity velocity_at(double t) const noexcept {
    const std::size_t n = std::min<std::size_t>(vel_head_, kVelocities);
    const Velocity* best = &vel_[(vel_head_ - 1) % kVelocities];
    for (std::size_t k = 0; k < n; ++k) {
      const Velocity& v = vel_[(vel_head_ - 1 - k) % kVelocities];
      if (v.t + 1e-9 < t) break;
      best = &v;
    }
    return *best;
  }
  /// SLAM's pose is that of the last cone frame's capture time (perception latency);
  /// the EKF's motion since then brings it to now.
  Pose2d current_pose(const estimation::VehicleEstimate& e) const noexcept {
    const Pose2d at = slam_->best_pose();
    const Pose2d then = velocity_at(t_slam_).ekf_pose, now = e.pose();
    const double c0 = std::cos(then.yaw), s0 = std::sin(then.yaw);
    const double dx = now.x - then.x, dy = now.y - then.y;
    const double fx = c0 * dx + s0 * dy, fy = -s0 * dx + c0 * dy;  // in the frame of `then`
    const double c1 = std::cos(at.yaw), s1 = std::sin(at.yaw);
    return Pose2d{at.x + c1 * fx - s1 * fy, at.y + s1 * fx + c1 * fy, wrap_angle(at.yaw + angle_diff(now.yaw, then.yaw))};
  }
  void remember_gnss(const estimation::SensorSample& s) noexcept {
    // A GNSS pose = a position and a heading with the same time stamp.
    if (const auto* p = std::get_if<estimation::GnssPositionSample>(&s)) {
      pending_pos_ = *p;
      have_pos_ = true;
    } else if (const auto* h = std::get_if<estimation::GnssHeadingSample>(&s)) {
      if (have_pos_ && std::abs(pending_pos_.t_s - h->t_s) < 1e-6 && gnss_n_ < kGnss) {
        gnss_[gnss_n_++] = {h->t_s, pending_pos_.position_m.x(), pending_pos_.position_m.y(), h->yaw_rad,
                            std::sqrt(0.5 * pending_pos_.cov_m2.trace()), std::sqrt(h->var_rad2)};
        have_pos_ = false;
      }
    }
  }
  void advance_slam(double t_target) noexcept {
    std::size_t g = 0;
    while (t_slam_ < t_target - 1e-9) {
      double t_next = t_target;
      while (g < gnss_n_ && gnss_[g].t <= t_slam_ + 1e-9) ++g;  // older than the filter: skipped
      if (g < gnss_n_ && gnss_[g].t < t_next) t_next = gnss_[g].t;
      const Velocity v = velocity_at(t_slam_ + 1e-9);
      if (v.t > t_slam_ + 1e-9 && v.t < t_next) t_next = v.t;
      (void)slam_->predict(t_next - t_slam_, v.vx, v.vy, v.r);
      t_slam_ = t_next;
      if (g < gnss_n_ && std::abs(gnss_[g].t - t_slam_) < 1e-6 && gnss_[g].sigma_xy > 0.0 && gnss_[g].sigma_yaw > 0.0) {
        (void)slam_->update_gnss(Pose2d{gnss_[g].x, gnss_[g].y, gnss_[g].yaw}, gnss_[g].sigma_xy, gnss_[g].sigma_yaw);
        ++g;
      }
    }
    // Keep the GNSS poses not yet reached.
    std::size_t k = 0;
    for (std::size_t i = g; i < gnss_n_; ++i) gnss_[k++] = gnss_[i];
    gnss_n_ = k;
  }
  void slam_update(const ConeFrame& f) noexcept {
    if (!std::isfinite(f.t_s) || f.t_s < t_slam_) return;  // out of order: the filter does not go back
    const Clock::time_point t0 = Clock::now();
    advance_slam(f.t_s);
    const auto r = slam_->update(f.cones);
    timings_.slam.record(seconds_since(t0), r.weights_reset || r.kidnap_alarm);
    if (r.kidnap_alarm && !r.relocalised) fault(StackFault::slam_diverged, "kidnap alarm: the map does not match");
  }

  // --- Laps: crossings of the line through the start pose, perpendicular to its heading. ---
  void count_laps(const estimation::VehicleEstimate& e) noexcept {
    const Eigen::Vector2d p(pose_.x, pose_.y);
    distance_since_lap_ += (p - last_pos_).norm();
    const Eigen::Vector2d h(std::cos(start_pose_.yaw), std::sin(start_pose_.yaw));
    const Eigen::Vector2d s(start_pose_.x, start_pose_.y);
    const double before = (last_pos_ - s).dot(h), after = (p - s).dot(h);
    last_pos_ = p;
    (void)e;
    if (before < 0.0 && after >= 0.0 && (p - s).norm() < 10.0 && distance_since_lap_ > o_.lap_min_distance_m) {
      ++laps_;
      distance_since_lap_ = 0.0;
      on_lap();
    }
  }
  void on_lap() noexcept {
    if (laps_ >= o_.mission.laps) {
      if (phase_ == StackPhase::mapping || phase_ == StackPhase::racing) {
        phase_ = StackPhase::stopping;
        reason_ = "mission laps done: braking to a standstill";
      }
      return;
    }
    if (laps_ == 1 && phase_ == StackPhase::mapping && o_.mission.slam == SlamMode::mapping_then_localisation)
      start_racing();
  }
  void start_racing() noexcept {
    // One-time set-up (allocates): freeze, plan the closed centerline, build the MPC.
    slam_->freeze_map();
    slam_->copy_best_map(map_);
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
    auto mpc = control::RtiMpcSolver::create(o_.vehicle, o_.mpc, *spline_);
    if (!mpc) {
      fault(StackFault::mpc_failed, "the MPC could not be created on the map's centerline");
      return;
    }
    mpc_.emplace(std::move(*mpc));
    phase_ = StackPhase::racing;
    reason_ = "racing on the frozen map";
  }

  /// The loop of a closed search: it may close at the start or at one of the first
  /// `closing_gates` gates; in the latter case the points before that gate (the start
  /// pose behind the line, say) are not part of the loop, and the closing point repeats
  /// the gate. Either way the loop is returned without the repeated point (a doubled or
  /// backward seam makes the periodic spline overshoot right where the MPC looks ahead).
  void closed_loop_points(std::span<const planning::PathPoint> path, std::vector<Eigen::Vector2d>& out) const {
    out.clear();
    const std::size_t n = path.size();
    std::size_t first = 0;
    for (std::size_t q = 1; q <= o_.planner.closing_gates && q + 2 < n; ++q)
      if (path[n - 1].gate >= 0 && path[q].gate == path[n - 1].gate) first = q;
    for (std::size_t i = first; i < n; ++i) out.push_back(path[i].position);
    if (out.size() > 3 && (out.back() - out.front()).norm() < o_.planner.close_radius_m) out.pop_back();
  }

  // --- Mapping lap: gate tree on the local map, pure pursuit on its path. ---
  void plan_local(double t) noexcept {
    const Clock::time_point t0 = Clock::now();
    slam_->copy_best_map(map_);
    local_.clear();
    const Eigen::Vector2d p(pose_.x, pose_.y);
    for (const auto& c : map_)
      if ((c.position - p).norm() < o_.local_view_m && local_.size() < local_.capacity()) local_.push_back(c);
    const auto r = planner_.search(local_, pose_);
    const bool found = r.ok() && r.path.size() >= 3;
    if (found) {
      path_.clear();
      for (const auto& pp : r.path) path_.push_back(pp.position);
      steer_path_.resize(path_.size());  // within the reserve: no allocation
      control::swept_path(path_, steer_path_, vehicle(), o_.mapping_swept_path_fraction);
      last_path_t_ = t;
    }
    timings_.planning.record(seconds_since(t0), !found);
  }
  void drive_mapping(double t, const estimation::VehicleEstimate& e, double& steer, double& force) noexcept {
    if (t >= next_plan_t_) {
      plan_local(t);
      next_plan_t_ = t + o_.planning_period_s;
    }
    if (t - last_path_t_ > o_.path_timeout_s) {
      fault(StackFault::no_path, "no local path for path_timeout_s");
      return;  // the caller brakes (phase stopping)
    }
    const Clock::time_point t0 = Clock::now();
    pure_pursuit(e, steer, force);
    timings_.control.record(seconds_since(t0));
    // The MPC's force state starts from the last command when it takes over (the car
    // drives the mapping lap's force until then, not 0 N).
    steer_cmd_ = steer;
    force_cmd_ = force;
  }
  void pure_pursuit(const estimation::VehicleEstimate& e, double& steer, double& force) const noexcept {
    const double v = std::max(0.0, e.vx_mps());
    if (path_.size() < 2) {
      steer = 0.0;
      force = speed_force(std::min(2.0, o_.mapping_max_speed_mps), v);
      return;
    }
    // Pure pursuit from the rear axle on the swept path (the car's swept band, not its
    // rear axle, centred on the gate midpoints; control/swept_path.hpp); lookahead grows
    // with speed. The speed limits below stay on the gate midpoints.
    const double c = std::cos(pose_.yaw), s = std::sin(pose_.yaw);
    const Eigen::Vector2d rear(pose_.x - c * vehicle().lr_m, pose_.y - s * vehicle().lr_m);
    const Eigen::Vector2d target = control::lookahead_point(steer_path_, rear, std::clamp(0.3 * v, 2.5, 8.0));
    const Eigen::Vector2d d = target - rear;
    const double alpha = angle_diff(std::atan2(d.y(), d.x()), pose_.yaw);
    steer = std::clamp(control::pure_pursuit_steer(vehicle().wheelbase_m(), alpha, d.norm()), -vehicle().max_steer_rad,
                       vehicle().max_steer_rad);
    // Speed: each corner's curvature limit plus what braking before it takes off, and a
    // stop within the path's length (the path ends where the mapped cones end).
    double v_curve = kNoLimit, path_len = 0.0;
    for (std::size_t i = 1; i < path_.size(); ++i) {
      path_len += (path_[i] - path_[i - 1]).norm();  // to corner i
      if (i + 1 < path_.size()) {
        const double kappa = std::abs(menger_curvature(path_[i - 1], path_[i], path_[i + 1]));
        const double braking_m = std::max(0.0, path_len - o_.mapping_curve_lag_s * v);
        if (kappa > 1e-6)
          v_curve = std::min(v_curve, std::sqrt(o_.mapping_lateral_accel_mps2 / kappa +
                                                2.0 * o_.mapping_curve_decel_mps2 * braking_m));
      }
    }
    const double v_stop = std::sqrt(2.0 * o_.mapping_path_decel_mps2 * std::max(0.0, path_len - 1.0));
    force = speed_force(std::min({o_.mapping_max_speed_mps, degraded_limit_, v_curve, std::max(v_stop, 2.0)}), v);
  }
  /// FastSLAM's motion-noise scale. Without the GNSS pose the cones must correct the pose:
  /// wider noise in racing, and in mapping when the GSS is gone too (the EKF's odometry
  /// then drifts; with the GSS the mapping lap's own noise measured better). With it, the
  /// cloud must be wide enough to follow the RTK pose (racing, and the map-building lap).
  double slam_noise_scale(bool gnss_lost, bool gss_lost) const noexcept {
    const bool racing = phase_ == StackPhase::racing, mapping = phase_ == StackPhase::mapping;
    if (gnss_lost) return racing || (mapping && gss_lost) ? o_.gnss_lost_slam_noise_scale : 1.0;
    const bool building_map =
        mapping && (o_.mission.slam == SlamMode::mapping || o_.mission.slam == SlamMode::mapping_then_localisation);
    return racing ? o_.racing_slam_noise_scale : building_map ? o_.mapping_slam_noise_scale : 1.0;
  }
  /// The degraded limit dt later: at once when raised; otherwise down from the current
  /// limit (or from the car's speed when a limit starts) at degraded_decel_mps2.
  double ramp_down(double target, double v, double dt) const noexcept {
    // A speed that is not finite (the step that raises estimator_invalid) starts at the target.
    const double start = std::isfinite(v) ? std::max(v, target) : target;
    const double from = degraded_limit_ >= kNoLimit ? start : degraded_limit_;
    return std::max(target, from - o_.degraded_decel_mps2 * std::max(dt, 0.0));
  }
  double speed_force(double v_target, double v) const noexcept {
    const double f = vehicle().mass_kg * 2.0 * (v_target - v) + resistance_force(vehicle(), v);
    return std::clamp(f, -vehicle().max_brake_force_N, vehicle().max_drive_force_N);
  }

  // --- Racing: the MPC on the frozen map's centerline, with the SLAM pose. ---
  void drive_racing(const StackInput& in, const estimation::VehicleEstimate& e, double& steer,
                    double& force) noexcept {
    if (in.t_s + 1e-9 >= next_mpc_t_) {
      next_mpc_t_ = (next_mpc_t_ < 0.0 ? in.t_s : next_mpc_t_) + o_.mpc.dt_s;
      control::MpcMeasurement m;
      m.state << pose_.x, pose_.y, pose_.yaw, std::max(e.vx_mps(), 0.0), e.vy_mps(), e.yaw_rate_radps();
      if (phase_ == StackPhase::stopping) (void)mpc_->set_speed_limit(std::max(0.0, e.vx_mps() - 1.0));
      else if (degraded_limit_ != mpc_limit_) {
        mpc_limit_ = degraded_limit_;
        (void)mpc_->set_speed_limit(std::min(mpc_limit_, o_.mpc.max_speed_mps));
      }
      m.steer_rad = in.steer_rad;
      m.force_N = force_cmd_;
      if (mpc_restart_due(in.t_s, e)) {
        mpc_->reset();
        ++mpc_restarts_;
        last_mpc_restart_t_ = in.t_s;
      }
      const Clock::time_point t0 = Clock::now();
      const control::MpcSolution sol = mpc_->solve(m);
      timings_.control.record(seconds_since(t0), !sol.usable());
      if (!sol.usable()) {
        ++mpc_failures_total_;
        if (++mpc_failures_in_row_ >= 2) fault(StackFault::mpc_failed, "the MPC failed twice in a row");
      } else {
        mpc_failures_in_row_ = 0;
        steer_cmd_ = sol.steer_cmd_rad;
        force_cmd_ = sol.force_cmd_N;
      }
    }
    steer = steer_cmd_;
    force = force_cmd_;
  }

  /// See mpc_restart_after_s: racing, at a standstill and without progress for that long
  /// (the no-progress clock), and no restart within that long either.
  bool mpc_restart_due(double t, const estimation::VehicleEstimate& e) const noexcept {
    const double after = o_.mpc_restart_after_s;
    return phase_ == StackPhase::racing && after > 0.0 && e.vx_mps() < 0.2 && t - progress_t_ >= after &&
           t - last_mpc_restart_t_ >= after;
  }

  void brake(const estimation::VehicleEstimate& e, double& steer, double& force) noexcept {
    const double v = std::max(0.0, e.vx_mps());
    if (phase_ == StackPhase::stopping && v < 0.05) {
      phase_ = StackPhase::stopped;
      if (fault_ == StackFault::none) reason_ = "mission finished: at standstill";
    }
    (void)steer;  // steering stays with the controller
    force = v < 0.05 ? -vehicle().max_brake_force_N
                     : std::max(-vehicle().max_brake_force_N, -vehicle().mass_kg * o_.stop_decel_mps2 +
                                                                   resistance_force(vehicle(), v));
  }

  AutonomousSystemOptions o_;
  estimation::VehicleEkf ekf_;
  std::unique_ptr<slam::FastSlam> slam_;  // FastSLAM is not movable; the system is
  planning::GateTreePlanner planner_;
  AsStateMachine as_;
  std::optional<planning::CenterlineSpline> spline_;
  std::optional<control::RtiMpcSolver> mpc_;
  // Mission path and its sequencer: heap, so the sequencer's pointer survives a move.
  std::unique_ptr<planning::MissionPath> mission_path_;
  std::unique_ptr<planning::MissionSequencer> sequencer_;
  MissionMonitor monitor_{o_.mission};
  bool ebs_triggered_ = false;
  estimation::GnssPositionSample avg_pos_{};
  bool avg_have_pos_ = false;
  double avg_x_ = 0.0, avg_y_ = 0.0, avg_sin_ = 0.0, avg_cos_ = 0.0, avg_first_t_ = 0.0, avg_last_t_ = 0.0;
  int avg_n_ = 0;

  StackPhase phase_ = StackPhase::waiting;
  StackFault fault_ = StackFault::none;
  const char* reason_ = "waiting for Go";
  double t_go_ = -1.0, t_slam_ = 0.0, t_start_ = 0.0, next_plan_t_ = 0.0, last_path_t_ = 0.0, next_mpc_t_ = -1.0;
  Pose2d pose_{}, start_pose_{};
  Eigen::Vector2d last_pos_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d progress_at_ = Eigen::Vector2d::Zero();  ///< where the no-progress clock restarted
  double progress_t_ = 0.0;
  double distance_since_lap_ = 0.0;
  int laps_ = 0;
  std::array<Velocity, kVelocities> vel_{};
  std::size_t vel_head_ = 0;
  std::array<GnssPose, kGnss> gnss_{};
  std::size_t gnss_n_ = 0;
  estimation::GnssPositionSample pending_pos_{};
  bool have_pos_ = false;
  std::vector<Coned> map_, local_;
  std::vector<Eigen::Vector2d> path_, centerline_;
  std::vector<Eigen::Vector2d> steer_path_;  // path_ for the rear axle (swept_path)
  double steer_cmd_ = 0.0, force_cmd_ = 0.0;
  int mpc_failures_in_row_ = 0, mpc_failures_total_ = 0, mpc_restarts_ = 0;
  double last_mpc_restart_t_ = -1e9;
  StackTimings timings_{};
  static constexpr double kNoLimit = 1e9;
  double last_gnss_t_ = -1e9, last_gss_t_ = -1e9, degraded_limit_ = kNoLimit, mpc_limit_ = kNoLimit;
  double t_last_step_ = 0.0;  ///< time of the previous step (the degraded limit's ramp)
  bool reason_is_degraded() const noexcept {
    return std::string_view(reason_) == "GNSS lost: slowed down" ||
           std::string_view(reason_) == "GNSS lost: localising on the map" ||
           std::string_view(reason_) == "GNSS and GSS lost: slowed down";
  }
};

}  // namespace fsd::mission
