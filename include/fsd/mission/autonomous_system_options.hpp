// SPDX-License-Identifier: MIT
#pragma once
// AutonomousSystemOptions: the full stack's configuration — the modules' options (their
// stack tunings: stack_defaults.hpp) and one options struct per part of the stack.
#include <cmath>
#include <cstddef>
#include <string>

#include "fsd/control/mapping_lap_tracker.hpp"
#include "fsd/core/option_check.hpp"
#include "fsd/control/mpc_options.hpp"
#include "fsd/estimation/vehicle_ekf_options.hpp"
#include "fsd/mission/as_state_machine.hpp"
#include "fsd/mission/degraded_sensors.hpp"
#include "fsd/mission/inspection.hpp"
#include "fsd/mission/lap_counter.hpp"
#include "fsd/mission/mission.hpp"
#include "fsd/mission/mission_path_runner.hpp"
#include "fsd/mission/racing_mpc.hpp"
#include "fsd/mission/stack_defaults.hpp"
#include "fsd/mission/supervisor.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/planning/gate_tree.hpp"
#include "fsd/slam/fast_slam_options.hpp"

namespace fsd::mission {

struct AutonomousSystemOptions {
  MissionSpec mission = mission_spec(MissionKind::trackdrive);
  VehicleParams vehicle{};
  estimation::VehicleEkfOptions ekf = stack_ekf_options();
  slam::FastSlamOptions slam = stack_slam_options();
  planning::GateTreeOptions planner = stack_planner_options();
  control::MpcOptions mpc = stack_mpc_options();
  AsStateMachineOptions as{};
  double planning_period_s = 0.1;  ///< the local planner runs this often in the mapping lap [s]
  double local_view_m = 25.0;      ///< mapped cones within this of the car go to the local planner [m]
  /// Plan with mapped cones the colour classifier never recognised (a colour-blind
  /// detector); otherwise they are not track cones (track_cones.hpp).
  bool plan_on_colourless_cones = false;
  double standstill_mps = 0.05;    ///< below this speed the car stands still (AS state machine, brakes) [m/s]
  double brake_below_mps = 0.5;    ///< ending a mission under the MPC, the brakes take over below this [m/s]
  control::MappingLapOptions mapping{};  ///< the mapping lap's tracker (pure pursuit + speed profile)
  SupervisorOptions supervisor{};        ///< faults and the safe stop
  DegradedSensorOptions degraded{};      ///< lost GNSS / GSS
  RacingMpcOptions racing{};             ///< the MPC as the stack drives it
  LapCounterOptions laps{};              ///< the timekeeping line
  MissionPathOptions paths{};            ///< acceleration, skidpad, EBS test
  InspectionOptions inspection{};
  std::size_t max_cones = 1024;  ///< map capacity (cones per particle map)

  bool valid(std::string* why) const {
    if (const Status s = validate(mission); !s.ok()) {
      if (why) *why = "mission spec invalid: " + s.message();
      return false;
    }
    return OptionCheck(why)
        .require(mission.path != PathSource::gate_tree || mission.stop == StopRule::after_last_lap,
                 "a gate-tree mission (trackdrive, autocross) ends after its last lap")
        .require((mission.path == PathSource::none) == (mission.stop == StopRule::after_duration),
                 "a mission without a path (inspection) is the one that ends after duration_s")
        .nested(vehicle)
        .nested(ekf)
        .nested(slam)
        .nested(planner)
        .nested(mpc)
        .nested(mapping)
        .nested(supervisor)
        .nested(degraded)
        .nested(racing)
        .nested(laps)
        .require(laps.stop_past_line_m >= vehicle.wheelbase_m() + vehicle.front_overhang_m + vehicle.rear_overhang_m,
                 "laps.stop_past_line_m must be at least the car's length")
        .satisfies([&](std::string* w) { return paths.valid(mission, w); })
        .satisfies([&](std::string* w) { return inspection.valid(vehicle, w); })
        .positive("planning_period_s", planning_period_s)
        .positive("local_view_m", local_view_m)
        .positive("standstill_mps", standstill_mps)
        .positive("brake_below_mps", brake_below_mps)
        .require(max_cones >= 16 && max_cones <= 100000, "max_cones must be in [16, 100000]")
        .ok();
  }
};

}  // namespace fsd::mission
