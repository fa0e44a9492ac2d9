// SPDX-License-Identifier: MIT
#pragma once
// AutonomousSystem: the one class that wires the stack for a mission, under the AS state
// machine. No I/O, deterministic; the caller hands in the sensor samples and cone frames
// that arrived since the previous step (time-ordered) and sends the returned command.
//
// Data flow per step (each part has its own header):
//   samples     -> VehicleEkf (velocities, yaw rate; the pose from GNSS)
//               -> DegradedSensors (GNSS / GSS lost: speed limits, SLAM noise)
//   cone frames -> SlamTimeAligner -> FastSLAM at each frame's capture time, with the GNSS
//                  poses as weights; the SLAM pose brought to now with the EKF's motion
//   pose        -> LapCounter (lap missions) or MissionPathRunner (path missions)
//               -> Supervisor (faults -> safe stop; the no-progress watch)
//   mapping lap: every planning_period_s the gate tree plans on the SLAM map around the
//                car; control::MappingLapTracker follows that local path
//   lap 1 done:  the map is frozen, the gate tree plans the closed centerline of the whole
//                map, and RacingMpc drives its spline; FastSLAM localises on the frozen map
//   path missions: RacingMpc drives the hard-coded path from the start; inspection sweeps
//                the steering (inspection.hpp)
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "fsd/control/mapping_lap_tracker.hpp"
#include "fsd/estimation/vehicle_ekf.hpp"
#include "fsd/mission/as_state_machine.hpp"
#include "fsd/mission/autonomous_system_options.hpp"
#include "fsd/mission/degraded_sensors.hpp"
#include "fsd/mission/inspection.hpp"
#include "fsd/mission/lap_counter.hpp"
#include "fsd/mission/mission_path_runner.hpp"
#include "fsd/mission/module_timing.hpp"
#include "fsd/mission/racing_mpc.hpp"
#include "fsd/mission/slam_time_aligner.hpp"
#include "fsd/mission/stack_io.hpp"
#include "fsd/mission/start_pose_average.hpp"
#include "fsd/mission/supervisor.hpp"
#include "fsd/mission/track_cones.hpp"
#include "fsd/models/resistance.hpp"
#include "fsd/planning/centerline_spline.hpp"
#include "fsd/planning/gate_tree.hpp"
#include "fsd/slam/fast_slam.hpp"

namespace fsd::mission {

class AutonomousSystem {
 public:
  static Expected<AutonomousSystem> create(const AutonomousSystemOptions& o);

  StackOutput step(const StackInput& in) noexcept;

  const estimation::VehicleEkf& ekf() const noexcept { return ekf_; }
  const slam::FastSlam& slam() const noexcept { return *slam_; }
  StackPhase phase() const noexcept { return phase_; }
  StackFault fault() const noexcept { return supervisor_.fault(); }
  /// The full-map centerline (after lap 1), else empty.
  const std::vector<Eigen::Vector2d>& centerline() const noexcept { return centerline_; }
  const std::optional<control::RtiMpcSolver>& mpc() const noexcept { return racing_.solver(); }
  int mpc_failures() const noexcept { return racing_.failures(); }
  /// Cold starts of the racing MPC for a car held at a standstill (RacingMpcOptions).
  int mpc_restarts() const noexcept { return racing_.restarts(); }
  /// The hard-coded mission path (acceleration, skidpad, EBS test) once started, else null.
  const planning::MissionPath* mission_path() const noexcept { return paths_.path(); }
  /// The mission path's phase at the stack's progress (finished without a mission path).
  planning::MissionPhase mission_phase() const noexcept { return paths_.phase(); }
  /// Per-module run time and failures since create() (fixed histograms: step() does not
  /// allocate to keep them). See ModuleTiming for what a call and a failure are.
  const StackTimings& timings() const noexcept { return timings_; }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point t0) noexcept {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  AutonomousSystem(const AutonomousSystemOptions& o, planning::GateTreePlanner planner,
                   control::MappingLapTracker tracker, slam::FastSlam slam);
  const VehicleParams& vehicle() const noexcept { return o_.vehicle; }

  bool estimate(const StackInput& in, estimation::VehicleEstimate& e) noexcept;
  AsInputs as_inputs(const StackInput& in, bool have_estimate, const estimation::VehicleEstimate& e) const noexcept;
  void try_start(double t, bool have_estimate, const estimation::VehicleEstimate& e) noexcept;
  void start(const estimation::VehicleEstimate& e, double t) noexcept;
  void start_mission_path() noexcept;
  void track(const StackInput& in, const estimation::VehicleEstimate& e, bool standstill) noexcept;
  void update_slam(const ConeFrame& f) noexcept;
  void follow_mission(double t, const estimation::VehicleEstimate& e, bool standstill) noexcept;
  void degrade(double t, const estimation::VehicleEstimate& e) noexcept;
  void on_lap() noexcept;
  void start_racing() noexcept;
  void closed_loop_points(std::span<const planning::PathPoint> path, std::vector<Eigen::Vector2d>& out) const;
  void drive(const StackInput& in, const estimation::VehicleEstimate& e, double& steer, double& force) noexcept;
  void plan_local(double t) noexcept;
  void drive_stopping(const StackInput& in, const estimation::VehicleEstimate& e, double& steer, double& force) noexcept;
  void locate_finish_line() noexcept;
  void drive_mapping(double t, const estimation::VehicleEstimate& e, double& steer, double& force,
                     double speed_limit_mps = DegradedSensors::kNoLimit) noexcept;
  void drive_racing(const StackInput& in, const estimation::VehicleEstimate& e, double& steer, double& force,
                    double stop_floor_mps = 0.0) noexcept;
  void brake(const estimation::VehicleEstimate& e, double& force) noexcept;
  void fault(StackFault f, const char* why) noexcept;
  void say(const char* reason) noexcept {
    reason_ = reason;
    shown_degraded_ = DegradedMode::none;
  }
  const char* racing_reason() const noexcept;

  AutonomousSystemOptions o_;
  estimation::VehicleEkf ekf_;
  std::unique_ptr<slam::FastSlam> slam_;  // on the heap: the large filter stays put when the system moves
  planning::GateTreePlanner planner_;
  control::MappingLapTracker tracker_;
  AsStateMachine as_;
  Supervisor supervisor_;
  DegradedSensors degraded_;
  SlamTimeAligner aligner_;
  StartPoseAverage start_average_;
  LapCounter lap_counter_;
  MissionPathRunner paths_;
  RacingMpc racing_;
  std::optional<planning::CenterlineSpline> spline_;
  StackTimings timings_{};

  StackPhase phase_ = StackPhase::waiting;
  const char* reason_ = "waiting for Go";
  DegradedMode shown_degraded_ = DegradedMode::none;  ///< reason_ shows this degraded mode
  bool ebs_triggered_ = false;
  double t_go_ = -1.0, t_start_ = 0.0, next_plan_t_ = 0.0, last_path_t_ = 0.0, t_last_step_ = 0.0;
  Pose2d pose_{}, start_pose_{};
  int laps_ = 0;
  std::vector<Coned> map_, local_;
  std::vector<Eigen::Vector2d> path_, centerline_;
};

}  // namespace fsd::mission

