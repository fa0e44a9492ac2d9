#pragma once
// fsd::planning — track centerline: gates, gate-tree search, arc-length cubic spline,
// Acceleration/Skidpad mission paths (header-only; depends on fsd::core).
#include "fsd/planning/centerline.hpp"
#include "fsd/planning/centerline_spline.hpp"
#include "fsd/planning/gate_tree.hpp"
#include "fsd/planning/gates.hpp"
#include "fsd/planning/mission_paths.hpp"
#include "fsd/planning/one_boundary_path.hpp"
