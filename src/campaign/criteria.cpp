// SPDX-License-Identifier: MIT
#include "fsd/campaign/criteria.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fsd::campaign {
namespace {

std::string fmt(double v, const char* f = "%.3f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

bool Criteria::valid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  auto positive = [](const std::optional<double>& v) { return !v || (std::isfinite(*v) && *v > 0.0); };
  if ((max_doo && *max_doo < 0) || (max_off_course && *max_off_course < 0) || (max_mpc_restarts && *max_mpc_restarts < 0))
    return fail("max_doo, max_off_course and max_mpc_restarts are counts >= 0");
  if (!positive(max_lap1_ratio) || !positive(max_lap_ratio))
    return fail("max_lap1_ratio and max_lap_ratio are ratios to the QSS bound > 0");
  if (!positive(max_map_rmse_m)) return fail("max_map_rmse_m must be > 0 m");
  return true;
}

double max_racing_ratio(const CaseOutcome& o) {
  double m = 0.0;
  for (std::size_t i = 1; i < o.lap_ratios.size(); ++i) m = std::max(m, o.lap_ratios[i]);
  return m;
}

Verdict evaluate(const Criteria& c, const CaseOutcome& o) {
  Verdict v;
  auto add = [&](std::string reason, std::string detail) { v.failures.push_back({std::move(reason), std::move(detail)}); };
  if (o.run == CaseOutcome::Run::not_run) {
    add("not run", "no result with this case's hash");
    return v;
  }
  if (o.run == CaseOutcome::Run::error) {
    add("fsd-sim error", o.error);
    return v;
  }
  if (c.finished && !o.finished) add("DNF: " + (o.dnf_reason.empty() ? std::string("not finished") : o.dnf_reason), "");
  if (c.max_doo && o.doo > *c.max_doo)
    add("DOO", "cones hit: " + std::to_string(o.doo) + " (limit " + std::to_string(*c.max_doo) + ")");
  if (c.max_off_course && o.off_course > *c.max_off_course)
    add("off-course", "off-course: " + std::to_string(o.off_course) + " (limit " + std::to_string(*c.max_off_course) + ")");
  if (c.max_lap1_ratio) {
    if (o.lap_ratios.empty()) add("lap 1 ratio", "no lap completed");
    else if (o.lap_ratios[0] > *c.max_lap1_ratio)
      add("lap 1 ratio", "lap 1 " + fmt(o.lap_ratios[0], "%.4f") + " x (limit " + fmt(*c.max_lap1_ratio) + ")");
  }
  if (c.max_lap_ratio) {
    for (std::size_t i = 1; i < o.lap_ratios.size(); ++i)
      if (o.lap_ratios[i] > *c.max_lap_ratio) {
        add("lap ratio", "lap " + std::to_string(i + 1) + " " + fmt(o.lap_ratios[i], "%.4f") + " x (limit " +
                              fmt(*c.max_lap_ratio) + ")");
        break;
      }
  }
  if (c.max_mpc_restarts) {
    if (!o.mpc_restarts) add("MPC restarts", "no stack block in summary.json (max_mpc_restarts needs the stack driver)");
    else if (*o.mpc_restarts > *c.max_mpc_restarts)
      add("MPC restarts", "restarts: " + std::to_string(*o.mpc_restarts) + " (limit " + std::to_string(*c.max_mpc_restarts) + ")");
  }
  if (c.max_map_rmse_m) {
    if (!o.map_rmse_m) add("map error", "no slam block in summary.json (max_map_rmse_m needs a SLAM map)");
    else if (!(*o.map_rmse_m <= *c.max_map_rmse_m))
      add("map error", "map RMSE " + fmt(*o.map_rmse_m, "%.4f") + " m (limit " + fmt(*c.max_map_rmse_m) + " m)");
  }
  v.passed = v.failures.empty();
  return v;
}

}  // namespace fsd::campaign
