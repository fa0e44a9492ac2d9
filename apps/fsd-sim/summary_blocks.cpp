// SPDX-License-Identifier: MIT
#include "summary_blocks.hpp"

#include <cstdio>

#include "json_writer.hpp"

namespace fsd::app {

std::string estimation_json(const closed_loop::EstimationErrors& e, const estimation::VehicleEkf& ekf) {
  JsonObject o;
  o.add("rmse_vx_mps", e.rmse_vx()).add("rmse_vy_mps", e.rmse_vy()).add("rmse_yaw_rate_radps", e.rmse_r())
      .add("rmse_position_m", e.rmse_pos()).add("rmse_yaw_rad", e.rmse_yaw()).add("max_vx_error_mps", e.max_vx_error)
      .add("mean_nees", e.mean_nees()).add("nees_in_95_bounds", e.nees_in_bounds_fraction()).add("finite", e.finite);
  JsonObject modes;
  for (auto m : {estimation::FallbackMode::all_sensors, estimation::FallbackMode::gnss_lost,
                 estimation::FallbackMode::gss_lost, estimation::FallbackMode::gnss_and_gss_lost})
    modes.add(estimation::to_string(m), ekf.time_in_mode_s(m));
  o.add("time_in_mode_s", modes).add("mode_switches", static_cast<unsigned long>(ekf.mode_switches()));
  return o.str();
}

std::string slam_json(const closed_loop::SlamErrors& e, std::size_t particles) {
  using closed_loop::SlamErrors;
  const auto all = e.all_pose_errors();
  JsonObject o;
  o.add("map_rmse_m", e.map_at_freeze.rmse_m)
      .add("pose_error_p95_m", SlamErrors::percentile(all, 0.95))
      .add("pose_error_median_m", SlamErrors::percentile(all, 0.5))
      .add("localisation_pose_error_median_m", SlamErrors::percentile(e.pose_errors_localisation_m, 0.5))
      .add("duplicates", static_cast<unsigned long>(e.map_at_freeze.duplicates))
      .add("missed_cones", static_cast<unsigned long>(e.map_at_freeze.missed))
      .add("false_cones", static_cast<unsigned long>(e.map_at_freeze.false_cones))
      .add("mapped_cones", static_cast<unsigned long>(e.map_at_freeze.mapped))
      .add("mis_association_rate", e.mis_association_rate())
      .add("map_frozen", e.frozen)
      .add("particles", static_cast<unsigned long>(particles));
  return o.str();
}

std::string control_json(const closed_loop::ControlStats& s) {
  JsonObject o;
  o.add("solve_ms_median", s.median_ms())
      .add("solve_ms_max", s.max_ms())
      .add("failures", s.failures)
      .add("solves", static_cast<unsigned long>(s.solve_ms.size()))
      .add("qp_iterations_max", s.qp_iterations_max)
      .add("qp_iteration_limit_hits", s.max_iteration_solves);
  return o.str();
}

std::string camera_perception_json(const closed_loop::CameraPerceptionStats& s) {
  using closed_loop::CameraPerceptionStats;
  JsonObject o;
  o.add("source", "rendered cameras").add("frames", s.frames).add("cones_in_view", s.cones_in_view)
      .add("cones_reported", s.cones_reported).add("recall", s.recall()).add("false_cones", s.false_cones)
      .add("colour_errors", s.colour_errors).add("failed_fits", s.failed_fits)
      .add("position_error_m_median", CameraPerceptionStats::percentile(s.position_error_m, 0.5))
      .add("position_error_m_p95", CameraPerceptionStats::percentile(s.position_error_m, 0.95))
      .add("position_nees_median", CameraPerceptionStats::percentile(s.nees, 0.5))
      .add("frame_ms_median", CameraPerceptionStats::percentile(s.frame_ms, 0.5))
      .add("frame_ms_max", CameraPerceptionStats::percentile(s.frame_ms, 1.0));
  return o.str();
}

std::string car_camera_json(const car::CarCameraCounts& n) {
  JsonObject o;
  o.add("source", "the car's rendered mono cameras").add("images", n.frames).add("cone_frames", n.cone_frames)
      .add("detections", n.detections).add("failed_fits", n.failed_fits).add("cones", n.cones)
      .add("processing_ms_max", n.max_processing_ms);
  return o.str();
}

std::string stack_modules_json(const mission::AutonomousSystem& s, const closed_loop::ModuleFailureLog* log) {
  const mission::StackTimings& t = s.timings();
  const mission::ModuleTiming* m[4] = {&t.ekf, &t.slam, &t.planning, &t.control};
  JsonObject o;
  for (int k = 0; k < 4; ++k) {
    JsonObject x;
    x.add("median_ms", 1e3 * m[k]->median_s()).add("p99_ms", 1e3 * m[k]->p99_s()).add("max_ms", 1e3 * m[k]->max_s());
    x.add("calls", static_cast<unsigned long>(m[k]->count())).add("failures", static_cast<unsigned long>(m[k]->failures()));
    if (log) {
      const closed_loop::ModuleFailureRecord& r = log->records()[static_cast<std::size_t>(k)];
      if (r.count) x.add("last_failure", r.last_reason).add("first_failure_t_s", r.first_t_s).add("last_failure_t_s", r.last_t_s);
      else x.raw("last_failure", "null").raw("first_failure_t_s", "null").raw("last_failure_t_s", "null");
    }
    o.add(mission::kStackModuleNames[k], x);
  }
  return o.str();
}

std::string stack_modules_text(const mission::AutonomousSystem& s, const closed_loop::ModuleFailureLog* log) {
  const mission::StackTimings& t = s.timings();
  const mission::ModuleTiming* m[4] = {&t.ekf, &t.slam, &t.planning, &t.control};
  std::string out;
  char buf[320];
  for (int k = 0; k < 4; ++k) {
    std::snprintf(buf, sizeof buf, "  %-8s median %.3f ms, p99 %.3f ms, max %.3f ms, %llu calls, %llu failures\n",
                  std::string(mission::kStackModuleNames[k]).c_str(), 1e3 * m[k]->median_s(), 1e3 * m[k]->p99_s(),
                  1e3 * m[k]->max_s(), static_cast<unsigned long long>(m[k]->count()),
                  static_cast<unsigned long long>(m[k]->failures()));
    out += buf;
    if (log && log->records()[static_cast<std::size_t>(k)].count) {
      const closed_loop::ModuleFailureRecord& r = log->records()[static_cast<std::size_t>(k)];
      std::snprintf(buf, sizeof buf, "           failures at t %.2f ... %.2f s, last: %s\n", r.first_t_s, r.last_t_s,
                    std::string(r.last_reason).c_str());
      out += buf;
    }
  }
  return out;
}

}  // namespace fsd::app
