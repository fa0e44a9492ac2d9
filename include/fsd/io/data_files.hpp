// SPDX-License-Identifier: MIT
#pragma once
// Where the project's shipped data lives at run time: the car's DBC (can/fsd.dbc), the
// cone detector's model (models/cone_centernet.onnx), the track files (tracks/...).
//
// An installed fsd keeps them in <prefix>/share/fsd/data; the build tree keeps a copy in
// <build>/share/fsd/data. Neither location is compiled into the programs as a path of the
// machine that built them, so an install can be moved and works without the sources.
// The data folder is, in this order:
//   1. $FSD_DATA_DIR, when set (it must then hold the file: no silent fallback);
//   2. share/fsd/data one or two folders above the running executable
//      (<prefix>/bin/.. for an install, <build>/apps/<app>/../.. or <build>/tests/.. in
//      the build tree);
//   3. the data folder of the install prefix the library was configured for (programs of
//      other projects linked against an installed fsd).
#include <filesystem>
#include <string_view>
#include <vector>

#include "fsd/core/status.hpp"

namespace fsd::io {

/// The candidate data folders in search order (without checking that they exist).
std::vector<std::filesystem::path> data_dirs();

/// The absolute path of `relative` (e.g. "can/fsd.dbc") in the first data folder that has
/// it; not_found naming every folder that was searched.
Expected<std::filesystem::path> data_file(std::string_view relative);

}  // namespace fsd::io
