#include "report.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "canvas.hpp"
#include "json_writer.hpp"

namespace fsd::app {
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string status_text(const sim::RunResult& r) {
  if (r.finished) return "finished";
  return "DNF: " + r.dnf_reason;
}

}  // namespace

std::string summary_json(const sim::Scenario& sc, const sim::RunResult& r, const RunInfo& info) {
  JsonObject o;
  o.add("mission", info.mission).add("track", info.track).add("driver", info.driver);
  o.add("seed", info.seed).add("finished", r.finished).add("dnf", r.dnf);
  if (r.dnf) o.add("dnf_reason", r.dnf_reason);
  std::string laps = "[";
  for (std::size_t i = 0; i < r.laps.size(); ++i) {
    const auto& l = r.laps[i];
    JsonObject lap;
    lap.add("time_s", l.time_s).add("bound_s", l.bound_s).add("ratio", l.ratio).add("doo", l.doo).add("off_course", l.off_course);
    laps += (i ? ", " : "") + lap.str();
  }
  o.raw("laps", laps + "]");
  o.add("doo_total", r.doo_total).add("off_course_total", r.off_course_total);
  o.add("max_lateral_error_m", r.max_lateral_error_m);
  o.add("time_s", r.time_s).add("penalised_time_s", r.penalised_time_s);
  o.add("bound_flying_lap_s", sc.profile.flying_lap_s);
  o.add("sim_time_s", r.sim_time_s).add("realtime_factor", info.realtime_factor);
  if (!info.estimation.empty()) o.raw("estimation", info.estimation);
  if (!info.slam.empty()) o.raw("slam", info.slam);
  if (!info.control.empty()) o.raw("control", info.control);
  if (!info.perception.empty()) o.raw("perception", info.perception);
  if (sc.discipline == sim::Discipline::skidpad) {
    JsonObject s;
    s.add("sequence_ok", r.skidpad.sequence_ok).add("error", r.skidpad.error)
        .add("right_timed_s", r.skidpad.right_timed_s).add("left_timed_s", r.skidpad.left_timed_s)
        .add("time_s", r.skidpad.time_s);
    o.add("skidpad", s);
  }
  if (sc.discipline == sim::Discipline::acceleration || sc.discipline == sim::Discipline::skidpad)
    o.add("stopped_in_exit_lane", r.stopped_in_exit_lane);
  return o.str() + "\n";
}

std::string timeseries_csv(const sim::RunResult& r) {
  std::string out =
      "t_s,x_m,y_m,yaw_rad,vx_mps,vy_mps,yaw_rate_radps,ax_mps2,ay_mps2,steer_cmd_rad,force_cmd_N,"
      "steer_rad,force_N,s_m,lateral_error_m,lap,gnss_fix,gnss_x_m,gnss_y_m,gss_vx_mps,"
      "imu_yaw_rate_radps,gss_ok,cones_seen\n";
  char buf[768];
  for (const auto& l : r.log) {
    std::snprintf(buf, sizeof buf,
                  "%.4f,%.4f,%.4f,%.5f,%.4f,%.4f,%.5f,%.4f,%.4f,%.5f,%.2f,%.5f,%.2f,%.3f,%.4f,%d,"
                  "%d,%.4f,%.4f,%.4f,%.5f,%d,%d\n",
                  l.t_s, l.x_m, l.y_m, l.yaw_rad, l.vx_mps, l.vy_mps, l.yaw_rate_radps, l.ax_mps2,
                  l.ay_mps2, l.steer_cmd_rad, l.force_cmd_N, l.steer_rad, l.force_N, l.s_m,
                  l.lateral_error_m, l.lap, l.gnss_fix, l.gnss_x_m, l.gnss_y_m, l.gss_vx_mps,
                  l.imu_yaw_rate_radps, l.gss_ok, l.cones_seen);
    out += buf;
  }
  return out;
}

std::string results_table(const sim::RunResult& r, const RunInfo& info) {
  std::string t;
  t += "lap   time [s]  bound [s]  ratio   DOO  OC\n";
  for (std::size_t i = 0; i < r.laps.size(); ++i) {
    const auto& l = r.laps[i];
    char buf[128];
    std::snprintf(buf, sizeof buf, "%3zu  %9.3f  %9.3f  %5.3f  %4d  %2d\n", i + 1, l.time_s, l.bound_s, l.ratio,
                  l.doo, l.off_course);
    t += buf;
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s | time %.3f s, penalised %.3f s | DOO %d, off-course %d | max lateral error %.2f m | "
                "real-time factor %.0fx\n",
                status_text(r).c_str(), r.time_s, r.penalised_time_s, r.doo_total, r.off_course_total,
                r.max_lateral_error_m, info.realtime_factor);
  t += buf;
  if (r.discipline == sim::Discipline::skidpad)
    t += r.skidpad.sequence_ok ? "skidpad: sequence right-right-left-left ok, result " + fmt("%.3f s", r.skidpad.time_s) + "\n"
                               : "skidpad: " + r.skidpad.error + "\n";
  if (r.discipline == sim::Discipline::acceleration || r.discipline == sim::Discipline::skidpad)
    t += std::string("stopped inside the exit lane: ") + (r.stopped_in_exit_lane ? "yes" : "no") + "\n";
  return t;
}

bool write_report_png(const sim::Scenario& sc, const sim::RunResult& r, const RunInfo& info,
                      const std::filesystem::path& png) {
  BoundingBox box = sc.track.bounding_box();
  for (const auto& l : r.log) box.extend({l.x_m, l.y_m});
  Canvas canvas(box, 1400, 50, 50);
  canvas.grid(10.0);
  canvas.track(sc.track);
  // Driven path coloured by speed (turbo colour map, slow = blue, fast = red).
  double vmax = 1.0;
  for (const auto& l : r.log) vmax = std::max(vmax, l.vx_mps);
  cv::Mat lut(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) lut.at<unsigned char>(0, i) = static_cast<unsigned char>(i);
  cv::Mat colors;
  cv::applyColorMap(lut, colors, cv::COLORMAP_TURBO);
  for (std::size_t i = 1; i < r.log.size(); ++i) {
    const int k = std::clamp(static_cast<int>(255.0 * r.log[i].vx_mps / vmax), 0, 255);
    const cv::Vec3b c = colors.at<cv::Vec3b>(0, k);
    canvas.line({r.log[i - 1].x_m, r.log[i - 1].y_m}, {r.log[i].x_m, r.log[i].y_m}, cv::Scalar(c[0], c[1], c[2]), 2);
  }
  const auto cones = sim::world_cones(sc.track);
  for (std::size_t i : r.hit_cones) {
    const cv::Point q = canvas.px(cones[i].position);
    cv::drawMarker(canvas.image(), q, colors::purple, cv::MARKER_TILTED_CROSS, 22, 3);
  }
  // FastSLAM's map over the true cones: a small ring per mapped cone.
  for (const auto& m : info.slam_map) cv::circle(canvas.image(), canvas.px(m), 7, colors::red, 1, cv::LINE_AA);
  canvas.scale_bar();
  canvas.title(info.mission + " on " + info.track + " (driver: " + info.driver + ", seed " +
               std::to_string(info.seed) + ") - " + status_text(r));
  std::vector<std::pair<std::string, cv::Scalar>> legend{{"blue", colors::blue}, {"yellow", colors::yellow},
                                                          {"orange", colors::orange}, {"cone hit (x)", colors::purple},
                                                          {"start pose", colors::red}};
  if (!info.slam_map.empty()) legend.push_back({"SLAM map (o)", colors::red});
  canvas.legend(legend);
  // Speed scale, top right of the track area.
  cv::Mat& img = canvas.image();
  const int x0 = img.cols - 330, y0 = 62;
  for (int i = 0; i < 200; ++i) {
    const cv::Vec3b c = colors.at<cv::Vec3b>(0, i * 255 / 199);
    cv::line(img, {x0 + i, y0}, {x0 + i, y0 + 12}, cv::Scalar(c[0], c[1], c[2]), 1);
  }
  canvas.text("0", {x0 - 14, y0 + 12}, 0.5);
  canvas.text(fmt("%.1f m/s", vmax), {x0 + 206, y0 + 12}, 0.5);

  // Lap table below the map.
  const std::string table = results_table(r, info);
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; a < table.size(); a = b + 1) {
    b = table.find('\n', a);
    if (b == std::string::npos) b = table.size();
    lines.push_back(table.substr(a, b - a));
  }
  cv::Mat panel(static_cast<int>(lines.size()) * 24 + 24, img.cols, CV_8UC3, colors::white);
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(panel, lines[i], {50, 28 + static_cast<int>(i) * 24}, cv::FONT_HERSHEY_PLAIN, 1.25,
                colors::dark, 1, cv::LINE_AA);
  cv::Mat out;
  cv::vconcat(img, panel, out);
  try {
    return cv::imwrite(png.string(), out);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace fsd::app
