// SPDX-License-Identifier: MIT
#pragma once
// fsd::models — vehicle parameters and continuous-time vehicle models (header-only).
#include "fsd/models/blended_model.hpp"
#include "fsd/models/dynamic_bicycle.hpp"
#include "fsd/models/integrators.hpp"
#include "fsd/models/kinematic_bicycle.hpp"
#include "fsd/models/qss_speed.hpp"
#include "fsd/models/resistance.hpp"
#include "fsd/models/rigid_body_model.hpp"
#include "fsd/models/tire.hpp"
#include "fsd/models/vehicle_params.hpp"
#include "fsd/models/vehicle_state.hpp"
