#pragma once
// summary.json's `control` block for runs driven by the MPC (fsd-sim --driver mpc).
#include <string>

#include "json_writer.hpp"
#include "mpc_driver.hpp"

namespace fsd::app {

inline std::string control_summary(const ControlStats& s) {
  JsonObject o;
  o.add("solve_ms_median", s.median_ms())
      .add("solve_ms_max", s.max_ms())
      .add("failures", s.failures)
      .add("solves", static_cast<unsigned long>(s.solve_ms.size()))
      .add("qp_iterations_max", s.qp_iterations_max)
      .add("qp_iteration_limit_hits", s.max_iteration_solves);
  return o.str();
}

}  // namespace fsd::app
