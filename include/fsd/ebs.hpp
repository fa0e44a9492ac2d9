// SPDX-License-Identifier: MIT
#pragma once
// fsd::ebs — emergency brake system: pneumatic/hydraulic circuit simulation, failure
// modes, check-up sequence, driving monitor and the fault-injection campaign.
#include "fsd/ebs/campaign.hpp"
#include "fsd/ebs/checkup.hpp"
#include "fsd/ebs/fault.hpp"
#include "fsd/ebs/monitor.hpp"
#include "fsd/ebs/pneumatic_circuit.hpp"
#include "fsd/ebs/scenario.hpp"
