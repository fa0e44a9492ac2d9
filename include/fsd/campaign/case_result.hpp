// SPDX-License-Identifier: MIT
#pragma once
// What one case left in its folder: result.json (written by the runner: hash, exit code)
// and fsd-sim's summary.json, read into the outcome the criteria judge and the flat list
// of figures the results table shows.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fsd/campaign/criteria.hpp"
#include "fsd/core/status.hpp"

namespace fsd::campaign {

/// A summary figure by its dotted path ("laps.2.ratio", "slam.map_rmse_m") and its JSON
/// text ("1.0534", "true", "lost"; strings unquoted, null empty).
struct Figure {
  std::string key;
  std::string value;
};

/// The runner's record of one fsd-sim run (DIR/cases/ID/result.json).
struct RunRecord {
  std::string id;
  std::string hash;
  int exit_code = 0;   ///< fsd-sim's exit code (0 finished, 1 DNF, 2 bad input or usage)
  int signal = 0;      ///< the signal that ended it, 0 when it exited
  double wall_s = 0.0; ///< wall-clock duration [s]
};

struct CaseResult {
  CaseOutcome outcome;
  std::vector<Figure> figures;  ///< deterministic figures, summary.json order
  std::vector<Figure> timings;  ///< wall-clock figures (realtime_factor, *_ms, wall_s)
};

/// True for figures that measure the machine, not the run (they differ between runs).
bool is_wall_clock_figure(std::string_view key);

std::string run_record_json(const RunRecord& r);
Expected<RunRecord> parse_run_record(const std::string& json, const std::string& source);

/// The outcome and figures of a summary.json.
Expected<CaseResult> parse_summary(const std::string& json, const std::string& source);

/// The case in `case_dir`: not run when there is no record or its hash is not `hash`; an
/// error (with fsd-sim's last stderr line) when fsd-sim exited with 2 or a signal.
CaseResult load_case_result(const std::filesystem::path& case_dir, const std::string& hash);

/// True when `case_dir` holds a complete result for `hash` (the case need not run again).
bool has_result(const std::filesystem::path& case_dir, const std::string& hash);

}  // namespace fsd::campaign
