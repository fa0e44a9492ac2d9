// SPDX-License-Identifier: MIT
#pragma once
// The usual mono baseline: cv::solvePnP on the cone keypoints (the published keypoint
// + PnP pipelines), for comparison with the ConeFitter in tests and benchmarks. The
// keypoint model's silhouette points lie in the vertical plane through the cone axis
// perpendicular to the viewing direction; that direction is taken from the box centre.
#include <Eigen/Core>

#include "fsd/core/status.hpp"
#include "fsd/perception/camera_model.hpp"
#include "fsd/perception/cone_model.hpp"
#include "fsd/perception/detection.hpp"

namespace fsd::vision {

/// Base centre of the cone in the vehicle frame from solvePnP (SOLVEPNP_ITERATIVE);
/// unavailable with fewer than 4 valid keypoints.
Expected<Eigen::Vector3d> solve_pnp_cone(const perception::PinholeCamera& camera,
                                         const perception::Detection& detection, perception::ConeSize size);

}  // namespace fsd::vision
