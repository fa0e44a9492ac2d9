// SPDX-License-Identifier: MIT
#include "report.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fsd/plot/canvas.hpp"
#include "fsd/core/angle.hpp"
#include "lap_plots.hpp"
#include "time_plot.hpp"

namespace fsd::app {
using closed_loop::score_map;
using closed_loop::SlamErrors;
using closed_loop::SlamMapErrors;
using plot::Canvas;
namespace colors = plot::colors;

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// The minimum-time lap [s] of the run's reference; NaN (JSON null) when it failed.
double min_time_lap_s(const RaceReference& ref) {
  return ref.lines ? ref.lines->min_time.profile.lap_s : std::numeric_limits<double>::quiet_NaN();
}
double min_curvature_lap_s(const RaceReference& ref) {
  return ref.lines ? ref.lines->min_curvature.profile.lap_s : std::numeric_limits<double>::quiet_NaN();
}

std::string status_text(const sim::RunResult& r) {
  if (r.finished) return "finished";
  return "DNF: " + r.dnf_reason;
}

double position_error(const StackTraceRow& s) {
  return std::hypot(s.estimate.x - s.truth.x, s.estimate.y - s.truth.y);
}

/// Mapped cone k's class: a true cone's nearest mapped cone maps it ("matched"); further
/// mapped cones on the same true cone are duplicates; cones near no true cone are false.
enum class MapClass { matched, duplicate, false_cone };
std::vector<MapClass> map_classes(const StackView& v) {
  std::vector<MapClass> c(v.map.size(), MapClass::false_cone);
  std::vector<int> nearest(v.truth.size(), -1);
  auto dist = [&](std::size_t k) { return (v.map[k].position - v.truth[static_cast<std::size_t>(v.truth_of[k])].position).norm(); };
  for (std::size_t k = 0; k < v.map.size(); ++k) {
    const int t = v.truth_of[k];
    if (t < 0) continue;
    int& n = nearest[static_cast<std::size_t>(t)];
    if (n < 0 || dist(k) < dist(static_cast<std::size_t>(n))) n = static_cast<int>(k);
    c[k] = MapClass::duplicate;
  }
  for (int n : nearest)
    if (n >= 0) c[static_cast<std::size_t>(n)] = MapClass::matched;
  return c;
}
const char* to_string(MapClass c) {
  return c == MapClass::matched ? "matched" : c == MapClass::duplicate ? "duplicate" : "false";
}

/// Grid values in metres along the canvas' left and bottom margins.
void axis_labels(Canvas& canvas, const BoundingBox& box, double step) {
  cv::Mat& img = canvas.image();
  char buf[32];
  for (double x = std::ceil(box.min.x() / step) * step; x <= box.max.x(); x += step) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    const cv::Point p = canvas.px({x, box.min.y()});
    cv::putText(img, buf, {p.x - 10, img.rows - 36}, cv::FONT_HERSHEY_SIMPLEX, 0.4, colors::grey, 1, cv::LINE_AA);
  }
  for (double y = std::ceil(box.min.y() / step) * step; y <= box.max.y(); y += step) {
    std::snprintf(buf, sizeof buf, "%.0f", y);
    const cv::Point p = canvas.px({box.min.x(), y});
    cv::putText(img, buf, {4, p.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, colors::grey, 1, cv::LINE_AA);
  }
  cv::putText(img, "x, y [m]", {4, img.rows - 36}, cv::FONT_HERSHEY_SIMPLEX, 0.4, colors::grey, 1, cv::LINE_AA);
}

cv::Mat text_panel(const std::string& text, int width) {
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; a < text.size(); a = b + 1) {
    b = text.find('\n', a);
    if (b == std::string::npos) b = text.size();
    lines.push_back(text.substr(a, b - a));
  }
  cv::Mat panel(static_cast<int>(lines.size()) * 24 + 24, width, CV_8UC3, colors::white);
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(panel, lines[i], {50, 28 + static_cast<int>(i) * 24}, cv::FONT_HERSHEY_PLAIN, 1.25, colors::dark, 1,
                cv::LINE_AA);
  return panel;
}

/// Side by side, top-aligned, on white.
cv::Mat hconcat_top(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat out(std::max(a.rows, b.rows), a.cols + b.cols, CV_8UC3, colors::white);
  a.copyTo(out(cv::Rect(0, 0, a.cols, a.rows)));
  b.copyTo(out(cv::Rect(a.cols, 0, b.cols, b.rows)));
  return out;
}
cv::Mat vconcat_left(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat out(a.rows + b.rows, std::max(a.cols, b.cols), CV_8UC3, colors::white);
  a.copyTo(out(cv::Rect(0, 0, a.cols, a.rows)));
  b.copyTo(out(cv::Rect(0, a.rows, b.cols, b.rows)));
  return out;
}

cv::Scalar turbo(const cv::Mat& colors, double u) {
  const cv::Vec3b c = colors.at<cv::Vec3b>(0, std::clamp(static_cast<int>(255.0 * u), 0, 255));
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}
cv::Mat turbo_lut() {
  cv::Mat lut(1, 256, CV_8UC1), colors;
  for (int i = 0; i < 256; ++i) lut.at<unsigned char>(0, i) = static_cast<unsigned char>(i);
  cv::applyColorMap(lut, colors, cv::COLORMAP_TURBO);
  return colors;
}
/// A colour scale 200 px wide at the top right of a canvas image, labelled.
void colour_scale(cv::Mat& img, const cv::Mat& colors, const std::string& what, const std::string& max_label) {
  const int x0 = img.cols - 330, y0 = 62;
  for (int i = 0; i < 200; ++i) cv::line(img, {x0 + i, y0}, {x0 + i, y0 + 12}, turbo(colors, i / 199.0), 1);
  cv::putText(img, "0", {x0 - 14, y0 + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colors::dark, 1, cv::LINE_AA);
  cv::putText(img, max_label, {x0 + 206, y0 + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colors::dark, 1, cv::LINE_AA);
  const int tw = cv::getTextSize(what, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, nullptr).width;
  cv::putText(img, what, {x0 - 24 - tw, y0 + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colors::dark, 1, cv::LINE_AA);
}

/// The stack's view: its final map over the true cones (matched / duplicate / false /
/// missed) and its estimated path coloured by the position error, over the true path.
cv::Mat stack_map_panel(const sim::Scenario& sc, const sim::RunResult& r, const StackView& v, const BoundingBox& box,
                        const PathErrors& pe) {
  Canvas canvas(box, 1400, 50, 50);
  canvas.grid(10.0);
  axis_labels(canvas, box, 10.0);
  canvas.track(sc.track);
  std::vector<Eigen::Vector2d> truth;
  truth.reserve(r.log.size());
  for (const auto& l : r.log) truth.emplace_back(l.x_m, l.y_m);
  canvas.polyline(truth, colors::dark, 1);
  const cv::Mat colors = turbo_lut();
  const double emax = std::max(0.5, pe.position_max_m);
  const auto& tr = *v.trace;
  for (std::size_t i = 1; i < tr.size(); ++i)
    canvas.line({tr[i - 1].estimate.x, tr[i - 1].estimate.y}, {tr[i].estimate.x, tr[i].estimate.y},
                turbo(colors, position_error(tr[i]) / emax), 2);
  cv::Mat& img = canvas.image();
  const auto cls = map_classes(v);
  std::vector<int> hits(v.truth.size(), 0);
  std::size_t n_matched = 0;
  for (std::size_t k = 0; k < v.map.size(); ++k) {
    const cv::Point q = canvas.px(v.map[k].position);
    switch (cls[k]) {
      case MapClass::matched:
        cv::circle(img, q, 8, colors::green, 2, cv::LINE_AA);
        ++n_matched;
        break;
      case MapClass::duplicate:
        cv::circle(img, q, 12, colors::purple, 2, cv::LINE_AA);
        cv::drawMarker(img, q, colors::purple, cv::MARKER_CROSS, 12, 2);
        break;
      case MapClass::false_cone: cv::drawMarker(img, q, colors::red, cv::MARKER_TILTED_CROSS, 18, 3); break;
    }
    if (v.truth_of[k] >= 0) ++hits[static_cast<std::size_t>(v.truth_of[k])];
  }
  for (std::size_t i = 0; i < v.truth.size(); ++i)
    if (!hits[i]) {
      const cv::Point q = canvas.px(v.truth[i].position);
      cv::rectangle(img, q - cv::Point(10, 10), q + cv::Point(10, 10), colors::dark, 2);
    }
  canvas.scale_bar();
  canvas.title("stack: SLAM map vs true cones, estimated path vs true path");
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "map RMSE %.3f m (%zu true cones, match radius %.1f m) | pose error RMSE %.3f m, p95 %.3f m, max %.3f m",
                v.map_errors.rmse_m, v.truth.size(), v.match_radius_m, pe.position_rmse_m, pe.position_p95_m,
                pe.position_max_m);
  cv::putText(img, buf, {50, 92}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colors::dark, 1, cv::LINE_AA);
  colour_scale(img, colors, "estimated path: position error", fmt("%.2f m", emax));
  canvas.legend({{"true cones", colors::grey},
                 {"true path", colors::dark},
                 {"matched " + std::to_string(n_matched) + " (o)", colors::green},
                 {"duplicate " + std::to_string(v.map_errors.duplicates) + " (+)", colors::purple},
                 {"false " + std::to_string(v.map_errors.false_cones) + " (x)", colors::red},
                 {"missed " + std::to_string(v.map_errors.missed) + " ([])", colors::dark}});
  return img;
}

/// Position error of the stack's pose over time, phases shaded, lap starts marked.
cv::Mat error_plot(const sim::RunResult& r, const StackView& v, const PathErrors& pe, int width) {
  const auto& tr = *v.trace;
  const double t0 = tr.empty() ? 0.0 : tr.front().t_s, t1 = tr.empty() ? 1.0 : tr.back().t_s;
  const double ymax = std::max(0.2, 1.1 * pe.position_max_m);
  char title[200];
  std::snprintf(title, sizeof title, "stack: position error of its pose vs the truth (RMSE %.3f m, heading RMSE %.2f deg)",
                pe.position_rmse_m, pe.heading_rmse_rad * 180.0 / 3.14159265358979);
  TimePlot plot(width, 380, t0, t1, 0.0, ymax, title, "t [s]", "position error [m]");
  const cv::Scalar mapping{250, 230, 210}, stopping{210, 230, 250};
  for (std::size_t i = 0, a = 0; i <= tr.size(); ++i) {
    if (i < tr.size() && tr[i].phase == tr[a].phase) continue;
    if (tr[a].phase == mission::StackPhase::mapping) plot.shade(tr[a].t_s, tr[i - 1].t_s, mapping);
    if (tr[a].phase == mission::StackPhase::stopping || tr[a].phase == mission::StackPhase::stopped)
      plot.shade(tr[a].t_s, tr[i - 1].t_s, stopping);
    a = i;
  }
  for (std::size_t i = 1; i < r.log.size(); ++i)
    if (r.log[i].lap != r.log[i - 1].lap && r.log[i].lap <= static_cast<int>(r.laps.size())) plot.vline(r.log[i].t_s, colors::grey, "lap " + std::to_string(r.log[i].lap));
  std::vector<double> x, y;
  x.reserve(tr.size());
  y.reserve(tr.size());
  for (const auto& s : tr) x.push_back(s.t_s), y.push_back(position_error(s));
  plot.series(x, y, colors::blue, 1);
  plot.legend({{"position error", colors::blue}, {"mapping lap", mapping}, {"stopping", stopping}});
  return plot.finish().clone();
}

}  // namespace

PathErrors path_errors(const std::vector<StackTraceRow>& trace) {
  PathErrors e;
  std::vector<double> d;
  d.reserve(trace.size());
  double se = 0.0, sh = 0.0;
  for (const auto& s : trace) {
    d.push_back(position_error(s));
    se += d.back() * d.back();
    const double h = angle_diff(s.estimate.yaw, s.truth.yaw);
    sh += h * h;
    e.position_max_m = std::max(e.position_max_m, d.back());
  }
  e.samples = d.size();
  if (d.empty()) return e;
  const double n = static_cast<double>(d.size());
  e.position_rmse_m = std::sqrt(se / n);
  e.heading_rmse_rad = std::sqrt(sh / n);
  e.position_p95_m = SlamErrors::percentile(std::move(d), 0.95);
  return e;
}

void score_stack_map(const mission::AutonomousSystem& s, StackView& v) {
  s.slam().copy_best_map(v.map);
  v.map_errors = score_map(v.map, v.truth, v.match_radius_m, &v.truth_of);
}

std::string stack_trace_csv(const std::vector<StackTraceRow>& trace) {
  std::string out = "t_s,x_m,y_m,yaw_rad,true_x_m,true_y_m,true_yaw_rad,position_error_m,phase\n";
  char buf[256];
  for (const auto& s : trace) {
    std::snprintf(buf, sizeof buf, "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s\n", s.t_s, s.estimate.x, s.estimate.y,
                  s.estimate.yaw, s.truth.x, s.truth.y, s.truth.yaw, position_error(s),
                  std::string(mission::to_string(s.phase)).c_str());
    out += buf;
  }
  return out;
}

std::string slam_map_csv(const StackView& v) {
  std::string out = "x_m,y_m,color,class,true_index,true_x_m,true_y_m,error_m\n";
  const auto cls = map_classes(v);
  char buf[256];
  for (std::size_t k = 0; k < v.map.size(); ++k) {
    const auto& c = v.map[k];
    const int t = v.truth_of[k];
    if (t >= 0) {
      const auto& p = v.truth[static_cast<std::size_t>(t)].position;
      std::snprintf(buf, sizeof buf, "%.6f,%.6f,%s,%s,%d,%.6f,%.6f,%.6f\n", c.position.x(), c.position.y(),
                    std::string(to_string(c.color)).c_str(), to_string(cls[k]), t, p.x(), p.y(), (c.position - p).norm());
    } else {
      std::snprintf(buf, sizeof buf, "%.6f,%.6f,%s,%s,-1,,,\n", c.position.x(), c.position.y(),
                    std::string(to_string(c.color)).c_str(), to_string(cls[k]));
    }
    out += buf;
  }
  return out;
}

std::string true_cones_csv(const StackView& v) {
  std::string out = "index,x_m,y_m,color\n";
  char buf[128];
  for (std::size_t i = 0; i < v.truth.size(); ++i) {
    const auto& c = v.truth[i];
    std::snprintf(buf, sizeof buf, "%zu,%.6f,%.6f,%s\n", i, c.position.x(), c.position.y(),
                  std::string(to_string(c.color)).c_str());
    out += buf;
  }
  return out;
}

Json summary_json(const sim::Scenario& sc, const sim::RunResult& r, const RunInfo& info) {
  Json o = {{"mission", info.mission}, {"track", info.track}, {"driver", info.driver},
            {"seed", info.seed}, {"finished", r.finished}, {"dnf", r.dnf}};
  if (!info.config.is_null()) o["config"] = info.config;
  if (r.dnf) o["dnf_reason"] = r.dnf_reason;
  Json laps = Json::array();
  for (const auto& l : r.laps) {
    Json lap = {{"time_s", l.time_s}, {"bound_s", l.bound_s}, {"ratio", l.ratio}};
    if (info.reference.applies) lap["min_time_ratio"] = l.time_s / min_time_lap_s(info.reference);
    if (l.standing_bound_s > 0.0) {
      lap["standing_bound_s"] = l.standing_bound_s;
      lap["standing_ratio"] = l.standing_ratio;
    }
    lap["doo"] = l.doo;
    lap["off_course"] = l.off_course;
    laps.push_back(std::move(lap));
  }
  o["laps"] = std::move(laps);
  o["doo_total"] = r.doo_total;
  o["off_course_total"] = r.off_course_total;
  o["max_lateral_error_m"] = r.max_lateral_error_m;
  o["time_s"] = r.time_s;
  o["penalised_time_s"] = r.penalised_time_s;
  o["bound_flying_lap_s"] = sc.profile.flying_lap_s;
  if (info.reference.applies) {
    o["min_time_lap_s"] = min_time_lap_s(info.reference);
    o["min_curvature_lap_s"] = min_curvature_lap_s(info.reference);
  }
  o["sim_time_s"] = r.sim_time_s;
  o["realtime_factor"] = info.realtime_factor;
  if (!info.estimation.is_null()) o["estimation"] = info.estimation;
  if (!info.slam.is_null()) o["slam"] = info.slam;
  if (!info.control.is_null()) o["control"] = info.control;
  if (!info.perception.is_null()) o["perception"] = info.perception;
  if (const StackView* v = info.stack) {
    // The stack's pose vs the truth at every control step after Go (stack_trace.csv).
    const PathErrors pe = path_errors(*v->trace);
    o["estimated_path"] = {{"samples", pe.samples}, {"position_error_rmse_m", pe.position_rmse_m},
                           {"position_error_p95_m", pe.position_p95_m}, {"position_error_max_m", pe.position_max_m},
                           {"heading_error_rmse_rad", pe.heading_rmse_rad}};
    // Its final map vs the true cones (slam_map.csv), the same figures as the oracle's block.
    const SlamMapErrors& m = v->map_errors;
    o["slam"] = {{"map_rmse_m", m.rmse_m}, {"mapped_cones", m.mapped}, {"true_cones", v->truth.size()},
                 {"duplicates", m.duplicates}, {"missed_cones", m.missed}, {"false_cones", m.false_cones},
                 {"match_radius_m", v->match_radius_m}, {"map", "final, best particle, cones seen at least twice"}};
  }
  if (sc.discipline == sim::Discipline::skidpad)
    o["skidpad"] = {{"sequence_ok", r.skidpad.sequence_ok}, {"error", r.skidpad.error},
                    {"right_timed_s", r.skidpad.right_timed_s}, {"left_timed_s", r.skidpad.left_timed_s},
                    {"time_s", r.skidpad.time_s}};
  if (sc.discipline == sim::Discipline::acceleration || sc.discipline == sim::Discipline::skidpad)
    o["stopped_in_exit_lane"] = r.stopped_in_exit_lane;
  if (sc.discipline == sim::Discipline::trackdrive || sc.discipline == sim::Discipline::autocross)
    o["stop_past_line_m"] = r.stop_past_line_m;
  return o;
}

std::string timeseries_csv(const sim::RunResult& r) {
  std::string out =
      "t_s,x_m,y_m,yaw_rad,vx_mps,vy_mps,yaw_rate_radps,ax_mps2,ay_mps2,steer_cmd_rad,force_cmd_N,"
      "steer_rad,force_N,s_m,lateral_error_m,lap,gnss_fix,gnss_x_m,gnss_y_m,gss_vx_mps,"
      "imu_yaw_rate_radps,gss_ok,cones_seen,false_cones_seen,wrong_colour_seen\n";
  char buf[768];
  for (const auto& l : r.log) {
    std::snprintf(buf, sizeof buf,
                  "%.4f,%.4f,%.4f,%.5f,%.4f,%.4f,%.5f,%.4f,%.4f,%.5f,%.2f,%.5f,%.2f,%.3f,%.4f,%d,"
                  "%d,%.4f,%.4f,%.4f,%.5f,%d,%d,%d,%d\n",
                  l.t_s, l.x_m, l.y_m, l.yaw_rad, l.vx_mps, l.vy_mps, l.yaw_rate_radps, l.ax_mps2,
                  l.ay_mps2, l.steer_cmd_rad, l.force_cmd_N, l.steer_rad, l.force_N, l.s_m,
                  l.lateral_error_m, l.lap, l.gnss_fix, l.gnss_x_m, l.gnss_y_m, l.gss_vx_mps,
                  l.imu_yaw_rate_radps, l.gss_ok, l.cones_seen, l.false_cones_seen, l.wrong_colour_seen);
    out += buf;
  }
  return out;
}

std::string results_table(const sim::RunResult& r, const RunInfo& info) {
  std::string t;
  // bound / ratio: the centerline's QSS lap; vs min time: lap time / the minimum-time lap.
  const bool vs_min = info.reference.applies;
  t += vs_min ? "lap   time [s]  bound [s]  ratio  vs min time   DOO  OC\n" : "lap   time [s]  bound [s]  ratio   DOO  OC\n";
  for (std::size_t i = 0; i < r.laps.size(); ++i) {
    const auto& l = r.laps[i];
    char buf[128];
    if (vs_min)
      std::snprintf(buf, sizeof buf, "%3zu  %9.3f  %9.3f  %5.3f  %11.3f  %4d  %2d\n", i + 1, l.time_s, l.bound_s,
                    l.ratio, l.time_s / min_time_lap_s(info.reference), l.doo, l.off_course);
    else
      std::snprintf(buf, sizeof buf, "%3zu  %9.3f  %9.3f  %5.3f  %4d  %2d\n", i + 1, l.time_s, l.bound_s, l.ratio,
                    l.doo, l.off_course);
    t += buf;
  }
  if (vs_min)
    t += info.reference.lines ? "bound: the centerline's QSS lap; vs min time: lap / the minimum-time lap " +
                                    fmt("%.3f s", min_time_lap_s(info.reference)) + " (minimum curvature " +
                                    fmt("%.3f s)\n", min_curvature_lap_s(info.reference))
                              : "no minimum-time reference: the race-line computation failed\n";
  if (!r.laps.empty() && r.laps[0].standing_bound_s > 0.0) {
    char line[160];
    std::snprintf(line, sizeof line,
                  "lap 1 from the standing start: bound %.3f s, ratio %.3f (the bound column is the flying lap's)\n",
                  r.laps[0].standing_bound_s, r.laps[0].standing_ratio);
    t += line;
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
  if (r.discipline == sim::Discipline::trackdrive || r.discipline == sim::Discipline::autocross)
    t += fmt("stopped %.1f m past the line\n", r.stop_past_line_m);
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
  // The minimum-time line beside the driven path.
  if (info.reference.lines) canvas.polyline(info.reference.lines->min_time.points, colors::dark, 1, true);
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
  if (info.reference.lines) legend.push_back({"minimum-time line", colors::dark});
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
  canvas.text("true path: speed", {x0 - 24 - 150, y0 + 12}, 0.5);
  axis_labels(canvas, box, 10.0);

  // With the stack: its map and path on the right, its pose error over time below; the
  // lap table (and the stack's module table) at the bottom.
  cv::Mat out = img;
  std::string table = results_table(r, info);
  if (const StackView* v = info.stack) {
    const PathErrors pe = path_errors(*v->trace);
    out = hconcat_top(out, stack_map_panel(sc, r, *v, box, pe));
    out = vconcat_left(out, error_plot(r, *v, pe, out.cols));
    table += v->modules_text;
  }
  if (const cv::Mat laps = lap_plots(sc, r, info.reference, out.cols); !laps.empty()) out = vconcat_left(out, laps);
  out = vconcat_left(out, text_panel(table, out.cols));
  try {
    return cv::imwrite(png.string(), out);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace fsd::app
