# SPDX-License-Identifier: MIT
fsd_add_module(core HEADER_ONLY DEPS Eigen3::Eigen FIND_DEPENDENCIES "Eigen3|3.4|NO_MODULE")
