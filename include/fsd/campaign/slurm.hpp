// SPDX-License-Identifier: MIT
#pragma once
// A Slurm job array for a campaign: one array task per chunk of cases, each running
// `fsd-campaign run --only I..J` into the shared output folder; `fsd-campaign report`
// merges afterwards (docs/campaigns.md).
#include <cstddef>
#include <filesystem>
#include <string>

namespace fsd::campaign {

struct SlurmOptions {
  std::string partition;             ///< --partition; empty = the cluster's default
  std::size_t chunk = 10;            ///< cases per array task [count]
  int cpus_per_task = 1;             ///< --cpus-per-task, also the task's -j [count]
  int time_limit_min = 0;            ///< --time per array task [min]; 0 = the partition's default
  std::string job_name = "fsd-campaign";  ///< --job-name

  bool valid(std::string* why) const;
};

/// Array tasks for `cases` cases.
std::size_t chunk_count(std::size_t cases, std::size_t chunk);

struct SlurmPaths {
  std::filesystem::path campaign_exe;   ///< fsd-campaign, as the nodes see it
  std::filesystem::path campaign_file;
  std::filesystem::path out_dir;        ///< the shared output folder
  std::filesystem::path fsd_sim;
};

/// The sbatch script (bash) for `cases` cases.
std::string slurm_script(const SlurmOptions& o, std::size_t cases, const SlurmPaths& paths);

/// `s` quoted for a POSIX shell (as it is when it holds only letters, digits and _./:=+-,@%).
std::string shell_quote(const std::string& s);

}  // namespace fsd::campaign
