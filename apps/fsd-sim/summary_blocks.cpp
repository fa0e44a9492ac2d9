// SPDX-License-Identifier: MIT
#include "summary_blocks.hpp"

#include <cstdio>

namespace fsd::app {

Json estimation_json(const closed_loop::EstimationErrors& e, const estimation::VehicleEkf& ekf) {
  Json o = {{"rmse_vx_mps", e.rmse_vx()}, {"rmse_vy_mps", e.rmse_vy()}, {"rmse_yaw_rate_radps", e.rmse_r()},
            {"rmse_position_m", e.rmse_pos()}, {"rmse_yaw_rad", e.rmse_yaw()}, {"max_vx_error_mps", e.max_vx_error},
            {"mean_nees", e.mean_nees()}, {"nees_in_95_bounds", e.nees_in_bounds_fraction()}, {"finite", e.finite}};
  Json modes = Json::object();
  for (auto m : {estimation::FallbackMode::all_sensors, estimation::FallbackMode::gnss_lost,
                 estimation::FallbackMode::gss_lost, estimation::FallbackMode::gnss_and_gss_lost})
    modes[std::string(estimation::to_string(m))] = ekf.time_in_mode_s(m);
  o["time_in_mode_s"] = std::move(modes);
  o["mode_switches"] = ekf.mode_switches();
  return o;
}

Json slam_json(const closed_loop::SlamErrors& e, std::size_t particles) {
  using closed_loop::SlamErrors;
  const auto all = e.all_pose_errors();
  return {{"map_rmse_m", e.map_at_freeze.rmse_m},
          {"pose_error_p95_m", SlamErrors::percentile(all, 0.95)},
          {"pose_error_median_m", SlamErrors::percentile(all, 0.5)},
          {"localisation_pose_error_median_m", SlamErrors::percentile(e.pose_errors_localisation_m, 0.5)},
          {"duplicates", e.map_at_freeze.duplicates},
          {"missed_cones", e.map_at_freeze.missed},
          {"false_cones", e.map_at_freeze.false_cones},
          {"mapped_cones", e.map_at_freeze.mapped},
          {"mis_association_rate", e.mis_association_rate()},
          {"map_frozen", e.frozen},
          {"particles", particles}};
}

Json control_json(const closed_loop::ControlStats& s) {
  return {{"solve_ms_median", s.median_ms()},
          {"solve_ms_max", s.max_ms()},
          {"failures", s.failures},
          {"solves", s.solve_ms.size()},
          {"qp_iterations_max", s.qp_iterations_max},
          {"qp_iteration_limit_hits", s.max_iteration_solves}};
}

Json camera_perception_json(const closed_loop::CameraPerceptionStats& s) {
  using closed_loop::CameraPerceptionStats;
  return {{"source", "rendered cameras"}, {"frames", s.frames}, {"cones_in_view", s.cones_in_view},
          {"cones_reported", s.cones_reported}, {"recall", s.recall()}, {"false_cones", s.false_cones},
          {"colour_errors", s.colour_errors}, {"failed_fits", s.failed_fits},
          {"position_error_m_median", CameraPerceptionStats::percentile(s.position_error_m, 0.5)},
          {"position_error_m_p95", CameraPerceptionStats::percentile(s.position_error_m, 0.95)},
          {"position_nees_median", CameraPerceptionStats::percentile(s.nees, 0.5)},
          {"frame_ms_median", CameraPerceptionStats::percentile(s.frame_ms, 0.5)},
          {"frame_ms_max", CameraPerceptionStats::percentile(s.frame_ms, 1.0)}};
}

Json car_camera_json(const car::CarCameraCounts& n, const char* detector) {
  return {{"source", "the car's rendered mono cameras"}, {"detector", detector}, {"images", n.frames}, {"cone_frames", n.cone_frames},
          {"detections", n.detections}, {"failed_fits", n.failed_fits}, {"cones", n.cones},
          {"processing_ms_max", n.max_processing_ms}};
}

Json stack_modules_json(const mission::AutonomousSystem& s, const closed_loop::ModuleFailureLog* log) {
  const mission::StackTimings& t = s.timings();
  const mission::ModuleTiming* m[4] = {&t.ekf, &t.slam, &t.planning, &t.control};
  Json o = Json::object();
  for (int k = 0; k < 4; ++k) {
    Json x = {{"median_ms", 1e3 * m[k]->median_s()}, {"p99_ms", 1e3 * m[k]->p99_s()}, {"max_ms", 1e3 * m[k]->max_s()},
              {"calls", m[k]->count()}, {"failures", m[k]->failures()}};
    if (log) {
      const closed_loop::ModuleFailureRecord& r = log->records()[static_cast<std::size_t>(k)];
      const bool failed = r.count != 0;
      x["last_failure"] = failed ? Json(r.last_reason) : Json(nullptr);
      x["first_failure_t_s"] = failed ? Json(r.first_t_s) : Json(nullptr);
      x["last_failure_t_s"] = failed ? Json(r.last_t_s) : Json(nullptr);
    }
    o[std::string(mission::kStackModuleNames[k])] = std::move(x);
  }
  return o;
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
