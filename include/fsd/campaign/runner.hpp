// SPDX-License-Identifier: MIT
#pragma once
// Runs a campaign's cases, each as its own fsd-sim process, at most `jobs` at a time.
// Resumable: a case whose folder holds a result with its hash is skipped. Atomic: fsd-sim
// writes into a temporary folder that is renamed into DIR/cases/ID only after it exited,
// so an interrupted campaign loses only the cases in flight.
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fsd/campaign/prepared_case.hpp"
#include "fsd/campaign/progress.hpp"
#include "fsd/core/status.hpp"

namespace fsd::campaign {

/// An inclusive range of case indices (--only I..J).
struct IndexRange {
  std::size_t first = 0;
  std::size_t last = 0;
};

/// "I..J" or "I" -> the range; an error names what is wrong.
Expected<IndexRange> parse_index_range(const std::string& text);

struct RunnerOptions {
  int jobs = 0;                           ///< parallel fsd-sim processes; 0 = all cores [count]
  std::filesystem::path fsd_sim;          ///< the fsd-sim executable
  std::filesystem::path out_dir;          ///< DIR (cases go to DIR/cases/ID)
  std::optional<IndexRange> only;         ///< run only these cases (indices; the range may end past the last)
  double progress_interval_s = 1.0;       ///< how often on_progress is called while cases run [s]
  const std::atomic<bool>* stop = nullptr;  ///< set: stop, end the running cases, record none of them

  bool valid(std::string* why) const;
};

struct RunnerSummary {
  std::size_t selected = 0;  ///< cases in the range
  std::size_t skipped = 0;   ///< had a result already
  std::size_t ran = 0;       ///< ran and recorded now
  std::size_t refused = 0;   ///< of ran: fsd-sim exited 2 or 64 (bad input)
  bool stopped = false;      ///< `stop` was set before all were done
  double wall_s = 0.0;
  std::string first_refusal; ///< the first refused case and fsd-sim's message
};

/// Runs the selected cases. A case fsd-sim refuses (exit 2/64) is recorded and no new case
/// is started after it: the campaign file needs fixing.
Expected<RunnerSummary> run_cases(const std::vector<PreparedCase>& cases, const RunnerOptions& o,
                                  const std::function<void(const Progress&)>& on_progress = {});

/// Folder of a case's result.
std::filesystem::path case_dir(const std::filesystem::path& out_dir, const std::string& id);

}  // namespace fsd::campaign
