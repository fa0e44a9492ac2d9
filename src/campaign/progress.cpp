// SPDX-License-Identifier: MIT
#include "fsd/campaign/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fsd::campaign {

double eta_s(const Progress& p) {
  if (p.done == 0) return -1.0;
  const std::size_t left = p.total - std::min(p.total, p.skipped + p.done);
  return p.elapsed_s / static_cast<double>(p.done) * static_cast<double>(left);
}

std::string format_duration(double s) {
  if (!(s >= 0.0)) return "--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

std::string progress_line(const Progress& p, int bar_width) {
  const std::size_t finished = std::min(p.total, p.skipped + p.done);
  const int filled = p.total ? static_cast<int>(static_cast<double>(bar_width) * static_cast<double>(finished) /
                                                static_cast<double>(p.total))
                             : bar_width;
  std::string line = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                     std::string(static_cast<std::size_t>(bar_width - filled), '.') + "] ";
  line += std::to_string(finished) + "/" + std::to_string(p.total);
  if (p.skipped) line += " (" + std::to_string(p.skipped) + " done before)";
  line += "  " + std::to_string(p.running) + " running";
  if (p.failed) line += "  " + std::to_string(p.failed) + " DNF/error";
  line += "  elapsed " + format_duration(p.elapsed_s) + "  ETA " + format_duration(eta_s(p));
  return line;
}

}  // namespace fsd::campaign
