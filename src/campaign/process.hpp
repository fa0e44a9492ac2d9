// SPDX-License-Identifier: MIT
#pragma once
// Child processes of the campaign runner (POSIX): start one with its output in files,
// collect whichever ends first.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fsd/core/status.hpp"

namespace fsd::campaign::detail {

/// Starts `exe args...` with stdout and stderr to the given files (stdin from /dev/null).
/// The child dies with the campaign (PR_SET_PDEATHSIG), so a killed campaign leaves no
/// simulations running.
Expected<pid_t> spawn(const std::filesystem::path& exe, const std::vector<std::string>& args,
                      const std::filesystem::path& stdout_file, const std::filesystem::path& stderr_file);

struct Ended {
  pid_t pid = 0;
  int exit_code = 0;  ///< when it exited
  int signal = 0;     ///< the signal that ended it, 0 when it exited
};

/// A child that has ended, without waiting; nullopt when none has.
std::optional<Ended> reap_one();

/// True when a process with this pid exists on this machine.
bool process_alive(pid_t pid);

}  // namespace fsd::campaign::detail
