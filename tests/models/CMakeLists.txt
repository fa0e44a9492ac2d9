# SPDX-License-Identifier: MIT
find_package(Ceres REQUIRED)  # only for ceres::Jet (automatic differentiation)
fsd_add_test_suite(models LIBS Ceres::ceres)
