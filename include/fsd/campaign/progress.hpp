// SPDX-License-Identifier: MIT
#pragma once
// The campaign's progress line on stderr: a bar, counts and the ETA from the cases done so
// far in this run (their elapsed time already reflects the parallel jobs).
#include <cstddef>
#include <string>

namespace fsd::campaign {

struct Progress {
  std::size_t total = 0;    ///< cases selected in this run
  std::size_t skipped = 0;  ///< already done before (resumed)
  std::size_t done = 0;     ///< finished in this run
  std::size_t failed = 0;   ///< of done: fsd-sim refused, crashed or DNF
  std::size_t running = 0;
  double elapsed_s = 0.0;   ///< since this run started
};

/// Seconds until the remaining cases are done at this run's rate; negative when unknown.
double eta_s(const Progress& p);

/// "1h02m", "4m05s", "12s".
std::string format_duration(double s);

/// "[#####.....] 37/230  2 running  1 DNF/error  elapsed 5m12s  ETA 20m03s".
std::string progress_line(const Progress& p, int bar_width = 30);

}  // namespace fsd::campaign
