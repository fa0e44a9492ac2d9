// SPDX-License-Identifier: MIT
#pragma once
// fsd::control: model predictive contouring control with blended vehicle models.
#include "fsd/control/linearise.hpp"
#include "fsd/control/lookahead_point.hpp"
#include "fsd/control/mapping_lap_tracker.hpp"
#include "fsd/control/mpc_options.hpp"
#include "fsd/control/mpc_solution.hpp"
#include "fsd/control/nlopt_solver.hpp"
#include "fsd/control/ocp.hpp"
#include "fsd/control/pure_pursuit.hpp"
#include "fsd/control/riccati_qp.hpp"
#include "fsd/control/rti_solver.hpp"
#include "fsd/control/trajectory.hpp"
