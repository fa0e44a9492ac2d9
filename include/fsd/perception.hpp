// SPDX-License-Identifier: MIT
#pragma once
// fsd::perception: cone perception from cameras and stereo depth (paper, "Perception").
#include "fsd/perception/camera_model.hpp"
#include "fsd/perception/centernet_decoder.hpp"
#include "fsd/perception/cone_fitter.hpp"
#include "fsd/perception/cone_model.hpp"
#include "fsd/perception/cone_projection.hpp"
#include "fsd/perception/dedup.hpp"
#include "fsd/perception/depth_cluster.hpp"
#include "fsd/perception/detection.hpp"
#include "fsd/perception/ground_plane.hpp"
#include "fsd/perception/keypoint_noise.hpp"
#include "fsd/perception/reference_cameras.hpp"
