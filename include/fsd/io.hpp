// SPDX-License-Identifier: MIT
#pragma once
// fsd::io — file formats (compiled library; only apps and tests use it).
#include "fsd/io/track_format.hpp"
#include "fsd/io/track_io.hpp"
