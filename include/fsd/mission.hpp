#pragma once
// fsd::mission — the AS state machine and the missions (header-only; depends on fsd::core).
#include "fsd/mission/as_state_machine.hpp"
#include "fsd/mission/mission.hpp"
#include "fsd/mission/autonomous_system.hpp"
#include "fsd/mission/stack_defaults.hpp"
