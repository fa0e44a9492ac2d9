// SPDX-License-Identifier: MIT
#pragma once
// fsd::plot — PNG figures in world metres with OpenCV (compiled; depends on fsd::core).
#include "fsd/plot/canvas.hpp"
