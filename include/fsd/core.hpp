// SPDX-License-Identifier: MIT
#pragma once
// fsd::core — vocabulary types shared by every module (header-only, Eigen only).
#include "fsd/core/angle.hpp"
#include "fsd/core/assert.hpp"
#include "fsd/core/cone.hpp"
#include "fsd/core/pose2.hpp"
#include "fsd/core/status.hpp"
#include "fsd/core/track.hpp"
