// SPDX-License-Identifier: MIT
#pragma once
// fsd::planning — track centerline: gates, gate-tree search, arc-length cubic spline,
// Acceleration/Skidpad mission paths, racing lines (minimum curvature, minimum time) inside
// the lane from the cones (header-only; depends on fsd::core and fsd::models).
#include "fsd/planning/box_qp.hpp"
#include "fsd/planning/centerline.hpp"
#include "fsd/planning/centerline_spline.hpp"
#include "fsd/planning/gate_tree.hpp"
#include "fsd/planning/gates.hpp"
#include "fsd/planning/mission_paths.hpp"
#include "fsd/planning/line_lap_time.hpp"
#include "fsd/planning/min_curvature_line.hpp"
#include "fsd/planning/min_time_line.hpp"
#include "fsd/planning/one_boundary_path.hpp"
#include "fsd/planning/race_lane.hpp"
#include "fsd/planning/race_line.hpp"
#include "fsd/planning/reference_lines.hpp"
