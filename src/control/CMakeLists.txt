# SPDX-License-Identifier: MIT
# fsd::control: the MPC. The OCP, the RTI-SQP and its Riccati interior-point QP are
# header-only templates; the NLopt reference backend is compiled (NLopt stays private).
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
fsd_add_module(control
  SOURCES nlopt_solver.cpp
  DEPS fsd::models fsd::planning Ceres::ceres
  PRIVATE_DEPS NLopt::nlopt
  FIND_DEPENDENCIES "Ceres" "NLopt")
