// SPDX-License-Identifier: MIT
#pragma once
// fsd::estimation — generic EKF and the paper's 8-state vehicle EKF with sensor
// health, fallback modes and out-of-sequence handling (header-only).
// Automatic differentiation with ceres::Jet is in fsd/estimation/autodiff.hpp
// (not included here: it needs the Ceres headers).
#include "fsd/estimation/chi_square.hpp"
#include "fsd/estimation/ekf.hpp"
#include "fsd/estimation/sensor_health.hpp"
#include "fsd/estimation/sensor_samples.hpp"
#include "fsd/estimation/update_result.hpp"
#include "fsd/estimation/vehicle_ekf.hpp"
#include "fsd/estimation/vehicle_ekf_options.hpp"
#include "fsd/estimation/vehicle_models.hpp"
