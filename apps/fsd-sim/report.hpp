#pragma once
// fsd-sim outputs: report.png, timeseries.csv, summary.json.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fsd/sim/runner.hpp"
#include "fsd/sim/scenario.hpp"

namespace fsd::app {

struct RunInfo {
  std::string mission, track, driver;
  unsigned long seed = 0;
  double realtime_factor = 0.0;
  double wall_s = 0.0;
  std::string estimation;  ///< JSON object with the EKF figures, empty without estimator
  std::string slam;        ///< JSON object with the FastSLAM figures, empty without --slam
  std::string control;     ///< JSON object with the MPC's solve times, empty unless --driver mpc
  std::string perception;  ///< JSON object with the camera perception figures, empty unless --perception camera
  std::vector<Eigen::Vector2d> slam_map;  ///< FastSLAM's final map (best particle), drawn over the true cones
};

std::string summary_json(const sim::Scenario& sc, const sim::RunResult& r, const RunInfo& info);
std::string timeseries_csv(const sim::RunResult& r);
std::string results_table(const sim::RunResult& r, const RunInfo& info);
bool write_report_png(const sim::Scenario& sc, const sim::RunResult& r, const RunInfo& info,
                      const std::filesystem::path& png);

}  // namespace fsd::app
