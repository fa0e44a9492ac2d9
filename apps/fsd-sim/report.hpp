// SPDX-License-Identifier: MIT
#pragma once
// fsd-sim outputs: report.png, timeseries.csv, summary.json.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fsd/core/cone.hpp"
#include "fsd/sim/cone_contact.hpp"
#include "fsd/sim/runner.hpp"
#include "fsd/sim/scenario.hpp"
#include "fsd/closed_loop/slam_driver.hpp"
#include "json.hpp"
#include "race_reference.hpp"
#include "stack_observer.hpp"

namespace fsd::app {

/// The stack's own view of the run (--driver stack), for the report: its pose per
/// control step beside the truth, and its final SLAM map matched to the true cones.
struct StackView {
  const std::vector<StackTraceRow>* trace = nullptr;
  std::vector<Coned> map;            ///< best particle, cones seen at least twice (what the planner uses)
  std::vector<sim::WorldCone> truth;  ///< the track's true cones
  std::vector<int> truth_of;          ///< per mapped cone: its true cone, -1 = false cone (score_map)
  closed_loop::SlamMapErrors map_errors{};
  double match_radius_m = 1.0;
  std::string modules_text;           ///< the per-module table (timings, failures, last reason)
};

/// Position / heading error of the stack's pose against the truth over the trace.
struct PathErrors {
  std::size_t samples = 0;
  double position_rmse_m = 0.0, position_p95_m = 0.0, position_max_m = 0.0, heading_rmse_rad = 0.0;
};
PathErrors path_errors(const std::vector<StackTraceRow>& trace);
/// Fills map, truth_of and map_errors of `v` from the stack's final map.
void score_stack_map(const mission::AutonomousSystem& s, StackView& v);
std::string stack_trace_csv(const std::vector<StackTraceRow>& trace);
std::string slam_map_csv(const StackView& v);
/// The true cones the simulator drove with, in slam_map.csv's true_index order: the file's
/// cones (duplicates merged) and the big orange cones it placed at unmarked timing lines.
std::string true_cones_csv(const StackView& v);

struct RunInfo {
  std::string mission, track, driver;
  unsigned long seed = 0;
  double realtime_factor = 0.0;
  double wall_s = 0.0;
  // summary.json's blocks; a null one is left out of the file.
  Json estimation;  ///< the EKF figures, null without estimator
  Json slam;        ///< the FastSLAM figures, null without --slam
  Json control;     ///< the MPC's solve times, null unless --driver mpc
  Json perception;  ///< the camera perception figures, null unless --perception camera
  Json config;      ///< the configuration profile (--config: path and hash)
  std::vector<Eigen::Vector2d> slam_map;  ///< FastSLAM's final map (best particle), drawn over the true cones
  const StackView* stack = nullptr;       ///< --driver stack: the stack's path and map vs the truth
  RaceReference reference;                ///< trackdrive/autocross: the minimum-time and minimum-curvature lines
};

/// summary.json's document; fsd-sim adds the stack's `modules` and `stack` at the end.
Json summary_json(const sim::Scenario& sc, const sim::RunResult& r, const RunInfo& info);
std::string timeseries_csv(const sim::RunResult& r);
std::string results_table(const sim::RunResult& r, const RunInfo& info);
bool write_report_png(const sim::Scenario& sc, const sim::RunResult& r, const RunInfo& info,
                      const std::filesystem::path& png);

}  // namespace fsd::app
