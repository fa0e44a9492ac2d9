// SPDX-License-Identifier: MIT
#pragma once
// fsd::vision: the OpenCV-dependent half of cone perception (detectors, synthetic
// camera, solvePnP baseline).
#include "fsd/vision/centernet_detector.hpp"
#include "fsd/vision/colour_detector.hpp"
#include "fsd/vision/frame_source.hpp"
#include "fsd/vision/opencv_views.hpp"
#include "fsd/vision/pnp_baseline.hpp"
#include "fsd/vision/synthetic_camera.hpp"
