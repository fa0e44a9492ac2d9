// SPDX-License-Identifier: MIT
#pragma once
// Location of the repository's data/ folder for tests (FSD_DATA_DIR overrides).
#include <cstdlib>
#include <filesystem>
#include <string>

#include "source_dir.hpp"

namespace fsd::testing {
inline std::filesystem::path data_path(const std::string& relative) {
  const char* env = std::getenv("FSD_DATA_DIR");
  const std::filesystem::path root = env ? std::filesystem::path(env) : std::filesystem::path(source_dir()) / "data";
  return root / relative;
}
}  // namespace fsd::testing
