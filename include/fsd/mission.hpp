// SPDX-License-Identifier: MIT
#pragma once
// fsd::mission — the AS state machine, the missions, and the full stack
// (AutonomousSystem) with its parts.
#include "fsd/mission/as_state_machine.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "fsd/mission/autonomous_system_options.hpp"
#include "fsd/mission/degraded_sensors.hpp"
#include "fsd/mission/finish_line.hpp"
#include "fsd/mission/gnss_pose.hpp"
#include "fsd/mission/inspection.hpp"
#include "fsd/mission/lap_counter.hpp"
#include "fsd/mission/mission.hpp"
#include "fsd/mission/mission_path_runner.hpp"
#include "fsd/mission/module_timing.hpp"
#include "fsd/mission/racing_mpc.hpp"
#include "fsd/mission/slam_time_aligner.hpp"
#include "fsd/mission/stack_defaults.hpp"
#include "fsd/mission/stack_io.hpp"
#include "fsd/mission/start_pose_average.hpp"
#include "fsd/mission/supervisor.hpp"
#include "fsd/mission/track_cones.hpp"
