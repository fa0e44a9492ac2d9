// SPDX-License-Identifier: MIT
#pragma once
// fsd::slam: FastSLAM 1.0 on cones (landmark EKFs, data association, weights,
// low-variance resampling), shared copy-on-write maps, prior maps
// (acceleration, skidpad) and localisation mode.
#include "fsd/slam/fast_slam.hpp"
#include "fsd/slam/fast_slam_options.hpp"
#include "fsd/slam/landmark.hpp"
#include "fsd/slam/naive_cone_map.hpp"
#include "fsd/slam/prior_maps.hpp"
#include "fsd/slam/resampling.hpp"
#include "fsd/slam/shared_cone_map.hpp"
#include "fsd/slam/slam_random.hpp"
