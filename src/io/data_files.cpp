// SPDX-License-Identifier: MIT
#include "fsd/io/data_files.hpp"

#include <cstdlib>
#include <string>
#include <system_error>

namespace fsd::io {

namespace {

std::filesystem::path executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

std::vector<std::filesystem::path> data_dirs() {
  if (const char* env = std::getenv("FSD_DATA_DIR"); env && *env) return {std::filesystem::path(env)};
  std::vector<std::filesystem::path> dirs;
  if (const std::filesystem::path exe = executable_dir(); !exe.empty()) {
    dirs.push_back((exe / ".." / "share" / "fsd" / "data").lexically_normal());
    dirs.push_back((exe / ".." / ".." / "share" / "fsd" / "data").lexically_normal());
  }
  dirs.emplace_back(FSD_INSTALL_DATA_DIR);
  return dirs;
}

Expected<std::filesystem::path> data_file(std::string_view relative) {
  const std::vector<std::filesystem::path> dirs = data_dirs();
  std::string searched;
  for (const std::filesystem::path& d : dirs) {
    const std::filesystem::path p = d / relative;
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p;
    searched += (searched.empty() ? "" : ", ") + d.string();
  }
  const bool env = std::getenv("FSD_DATA_DIR") && *std::getenv("FSD_DATA_DIR");
  return Status(StatusCode::not_found, "data file " + std::string(relative) + " not found in " + searched +
                                           (env ? " ($FSD_DATA_DIR)" : " (set FSD_DATA_DIR to the folder that has it)"));
}

}  // namespace fsd::io
