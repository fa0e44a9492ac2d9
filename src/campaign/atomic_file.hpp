// SPDX-License-Identifier: MIT
#pragma once
// Files that appear whole or not at all: written to a unique temporary name in the same
// folder, then renamed (rename is atomic within a file system, also on NFS for one client).
#include <filesystem>
#include <string>

#include "fsd/core/status.hpp"

namespace fsd::campaign::detail {

Status write_atomically(const std::filesystem::path& path, const std::string& content);

/// Reads a whole file; nullopt-like error when missing.
Expected<std::string> read_text(const std::filesystem::path& path);

/// The last non-empty line of a text file ("" when missing or empty).
std::string last_line_of(const std::filesystem::path& path);

/// "<host>-<pid>": names temporary files and folders so that processes on different
/// machines sharing the output folder never pick the same one.
std::string process_tag();

}  // namespace fsd::campaign::detail
