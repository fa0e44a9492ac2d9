// SPDX-License-Identifier: MIT
#pragma once
// The apps' command-line convention (docs/architecture.md, "Command-line conventions"):
//   --help / -h     usage on stdout, exit 0
//   --version       "<app> <fsd version>" on stdout, exit 0
//   exit 2          a usage error (unknown flag, missing or bad value), bad input, or an
//                   output path that cannot be written; the message is on stderr
// Every output path is checked before the work starts (check_output_file,
// prepare_output_dir), and "wrote X" is printed only after X was closed without error
// (write_text_file, close_checked).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

#include "fsd/version.hpp"

namespace fsd::app {

inline constexpr int kExitUsage = 2;   ///< usage error or bad input
inline constexpr int kExitOutput = 2;  ///< an output that cannot be written: the same code

/// With --help or -h among the arguments: `usage` on stdout, exit code 0; with --version:
/// "<app> <fsd version>", exit code 0; otherwise nothing.
inline std::optional<int> help_or_version(int argc, char** argv, std::string_view app, std::string_view usage) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      return 0;
    }
    if (a == "--version") {
      std::cout << app << ' ' << fsd::version_string << '\n';
      return 0;
    }
  }
  return std::nullopt;
}

/// "<what>: <strerror(errno)>".
inline std::string with_errno(const std::string& what) { return what + ": " + std::strerror(errno); }

/// Empty when `file` can be written: it is not a folder, its folder exists, and the file
/// can be opened for writing (an existing file is not changed, a new one is removed
/// again). Otherwise why not, naming the path.
inline std::string check_output_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) return "cannot write " + file.string() + ": it is a folder";
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    return "cannot write " + file.string() + ": the folder " + dir.string() + " does not exist";
  const bool existed = std::filesystem::exists(file, ec);
  // O_NONBLOCK: a FIFO without a reader fails here instead of blocking.
  const int fd = ::open(file.c_str(), (existed ? O_WRONLY : O_WRONLY | O_CREAT | O_EXCL) | O_NONBLOCK, 0644);
  if (fd < 0) return with_errno("cannot write " + file.string());
  ::close(fd);
  if (!existed) ::unlink(file.c_str());
  return {};
}

/// Empty when a file can be made in `dir` (a probe file, removed again); else why not.
inline std::string probe_dir(const std::filesystem::path& dir) {
  const std::filesystem::path probe = dir / (".fsd-write-test-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) return with_errno("cannot write to the folder " + dir.string());
  ::close(fd);
  ::unlink(probe.c_str());
  return {};
}

/// Empty when `dir` could be created and written, checked without creating anything:
/// its nearest existing ancestor (or itself) is a folder a file can be made in. For an
/// app that checks its input after parsing but must not create a folder for bad input.
inline std::string check_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(dir, ec);
  if (ec) return "cannot create the folder " + dir.string() + ": " + ec.message();
  while (!std::filesystem::exists(p, ec) && p.has_relative_path()) p = p.parent_path();
  if (!std::filesystem::is_directory(p, ec))
    return "cannot create the folder " + dir.string() + ": " + p.string() + " is not a folder";
  if (std::string why = probe_dir(p); !why.empty()) return "cannot create the folder " + dir.string() + ": " + why;
  return {};
}

/// Empty when `dir` exists or was created and a file can be made in it (a probe file,
/// removed again). Otherwise why not, naming the path.
inline std::string prepare_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "cannot create the folder " + dir.string() + ": " + ec.message();
  if (!std::filesystem::is_directory(dir, ec)) return "cannot write to " + dir.string() + ": not a folder";
  return probe_dir(dir);
}

/// Closes `f` (flushing it); empty when every write and the close succeeded, else why
/// not, naming `path`.
inline std::string close_checked(std::ofstream& f, const std::filesystem::path& path) {
  errno = 0;
  f.close();
  if (f.fail()) return errno ? with_errno("cannot write " + path.string()) : "cannot write " + path.string();
  return {};
}

/// Writes `content` to `path` (replacing it) and closes it; empty on success, else why
/// not (strerror), naming `path`.
inline std::string write_text_file(const std::filesystem::path& path, std::string_view content) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return with_errno("cannot write " + path.string());
  const bool written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int saved = errno;
  if (std::fclose(f) != 0 || !written) {
    if (!written) errno = saved;
    return with_errno("cannot write " + path.string());
  }
  return {};
}

}  // namespace fsd::app
