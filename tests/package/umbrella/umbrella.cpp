// SPDX-License-Identifier: MIT
// fsd::fsd links every installed module.
#include "fsd/core.hpp"
#include "fsd/io.hpp"

int main() { return fsd::io::builtin_track_names().size() == 3 ? 0 : 1; }
