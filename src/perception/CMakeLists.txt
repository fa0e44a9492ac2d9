# SPDX-License-Identifier: MIT
# Header-only; Ceres for ceres::TinySolver and ceres::Jet in the ConeFitter.
find_package(Ceres REQUIRED)
fsd_add_module(perception HEADER_ONLY DEPS fsd::core Ceres::ceres FIND_DEPENDENCIES "Ceres")
