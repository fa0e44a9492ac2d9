// SPDX-License-Identifier: MIT
#include "fsd/campaign/slurm.hpp"

#include <algorithm>
#include <cctype>
#include <string_view>

namespace fsd::campaign {

bool SlurmOptions::valid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (chunk < 1) return fail("chunk must be at least 1 case per array task");
  if (cpus_per_task < 1 || cpus_per_task > 1024) return fail("cpus_per_task must be in [1, 1024]");
  if (time_limit_min < 0) return fail("time_limit_min must be >= 0 (0: the partition's default)");
  auto plain = [](const std::string& s) {
    return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == ','; });
  };
  if (!plain(partition)) return fail("partition: letters, digits and _ - . , only");
  if (job_name.empty() || !plain(job_name)) return fail("job_name: letters, digits and _ - . , only");
  return true;
}

std::size_t chunk_count(std::size_t cases, std::size_t chunk) { return chunk == 0 ? 0 : (cases + chunk - 1) / chunk; }

std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_./:=+-,@%").find(c) != std::string_view::npos;
  });
  if (plain) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string slurm_script(const SlurmOptions& o, std::size_t cases, const SlurmPaths& p) {
  const std::size_t tasks = chunk_count(cases, o.chunk);
  const std::string logs = (p.out_dir / "slurm").string();
  std::string s = "#!/bin/bash\n";
  s += "# fsd-campaign: " + std::to_string(cases) + " cases in " + std::to_string(tasks) + " array tasks of up to " +
       std::to_string(o.chunk) + " cases.\n";
  s += "#SBATCH --job-name=" + o.job_name + "\n";
  s += "#SBATCH --array=0-" + std::to_string(tasks == 0 ? 0 : tasks - 1) + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (o.time_limit_min > 0) s += "#SBATCH --time=" + std::to_string(o.time_limit_min) + "\n";
  s += "#SBATCH --output=" + logs + "/task-%A_%a.log\n";
  s += "set -euo pipefail\n";
  s += "chunk=" + std::to_string(o.chunk) + "\n";
  s += "cases=" + std::to_string(cases) + "\n";
  s += "first=$(( SLURM_ARRAY_TASK_ID * chunk ))\n";
  s += "last=$(( first + chunk - 1 ))\n";
  s += "if [ \"$last\" -ge \"$cases\" ]; then last=$(( cases - 1 )); fi\n";
  s += "exec " + shell_quote(p.campaign_exe.string()) + " run " + shell_quote(p.campaign_file.string()) + " --out " +
       shell_quote(p.out_dir.string()) + " --only \"$first..$last\" -j \"${SLURM_CPUS_PER_TASK:-1}\" --fsd-sim " +
       shell_quote(p.fsd_sim.string()) + "\n";
  return s;
}

}  // namespace fsd::campaign
