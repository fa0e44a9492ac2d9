// SPDX-License-Identifier: MIT
#pragma once
// Pass criteria of a campaign and the verdict on one case. A case passes when its
// fsd-sim run produced a summary and every set limit holds; an unset limit (nullopt) is
// not checked.
#include <optional>
#include <string>
#include <vector>

namespace fsd::campaign {

struct Criteria {
  bool finished = true;                     ///< the run must finish (no DNF)
  std::optional<int> max_doo = 0;           ///< cones hit over the run [count]
  std::optional<int> max_off_course = 0;    ///< off-course excursions over the run [count]
  std::optional<double> max_lap1_ratio;     ///< lap 1 time / flying-lap QSS bound [-]
  std::optional<double> max_lap_ratio;      ///< laps 2..n time / flying-lap QSS bound, each [-]
  std::optional<int> max_mpc_restarts;      ///< the stack's MPC cold restarts [count]
  std::optional<double> max_map_rmse_m;     ///< final SLAM map RMSE against the true cones [m]

  bool valid(std::string* why) const;
};

/// The figures of one case that the criteria look at (from its summary.json and run).
struct CaseOutcome {
  enum class Run { not_run, error, ran };
  Run run = Run::not_run;                   ///< ran: fsd-sim wrote a summary
  std::string error;                        ///< Run::error: what went wrong (exit code, signal, stderr)
  bool finished = false;
  std::string dnf_reason;                   ///< empty when finished
  int doo = 0;                              ///< cones hit [count]
  int off_course = 0;                       ///< off-course excursions [count]
  std::vector<double> lap_ratios;           ///< per completed lap, lap 1 first [-]
  std::optional<int> mpc_restarts;          ///< absent without the stack
  std::optional<double> map_rmse_m;         ///< absent without a SLAM map
};

/// One broken criterion: `reason` is the category counted in the report ("DOO",
/// "DNF: stuck"), `detail` the case's figure against the limit.
struct Failure {
  std::string reason;
  std::string detail;
};

struct Verdict {
  bool passed = false;
  std::vector<Failure> failures;  ///< empty when passed
};

Verdict evaluate(const Criteria& criteria, const CaseOutcome& outcome);

/// The largest ratio of laps 2..n (0 when there are none).
double max_racing_ratio(const CaseOutcome& outcome);

}  // namespace fsd::campaign
