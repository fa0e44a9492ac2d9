// SPDX-License-Identifier: MIT
// fsd-ebs: the EBS fault-injection campaign and single-fault scenarios.
//
//   fsd-ebs [--max-faults N] [--threads N] [--one-sensor] [--csv FILE]
//           [--json FILE|-] [--quiet]
//       Runs every set of 1..N faults (default 3) as manual and autonomous starts,
//       prints the coverage by fault count and by component, lists every undetected
//       unsafe combination and, with --csv, writes the per-combination CSV.
//   fsd-ebs --fault "rear.regulator:too_high[+front.line_sensor:constant_low]"
//           [--mode autonomous|manual] [--png FILE] [--trace-csv FILE] [--one-sensor]
//       Runs one scenario; --png plots its pressure traces, --trace-csv writes them.
// Files are written only where a flag names them, each checked before the run
// (apps/common/cli.hpp).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "fsd/ebs.hpp"
#include "json.hpp"

namespace {
using namespace fsd::ebs;

struct Args {
  std::size_t max_faults = 3;
  unsigned threads = 0;
  bool one_sensor = false;
  bool quiet = false;
  std::string csv;  // empty: no CSV (nothing is written unless a flag names the file)
  std::string json;
  std::string fault;
  std::string mode = "autonomous";
  std::string png;
  std::string trace_csv;
};

// The two ways to run it (printed after the option list).
constexpr const char* kNotes =
    "The campaign (no --fault) runs every set of 1..N faults (default 3); --csv FILE writes one row per\n"
    "combination, --json FILE (or - for stdout) the coverage. --fault runs one scenario;\n"
    "--png FILE plots its pressure traces, --trace-csv FILE writes them. Nothing is written\n"
    "unless a flag names the file; every output is checked before the run.\n"
    "Exit codes: 0 ok, 1 the simulation failed, 2 usage error, bad input or an output\n"
    "that cannot be written.\n";

// An empty fault set would silently run the whole campaign instead.
CLI::Validator fault_set() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        return v.empty() ? "needs a fault set such as front.regulator:too_high, got ''" : std::string();
      },
      "circuit.part:mode[+...]");
}

void add_options(CLI::App& app, Args& a) {
  app.add_option("--max-faults", a.max_faults, "campaign: every set of 1..N faults (default 3)")
      ->check(fsd::app::integer_in(1, static_cast<long long>(kMaxFaults)));
  app.add_option("--threads", a.threads, "campaign threads (default 0: all cores)")
      ->check(fsd::app::integer_in(0, 4096, "[0, 4096] (0: all cores)"));
  app.add_flag("--one-sensor", a.one_sensor, "no tank pressure sensor fitted");
  app.add_flag("--quiet", a.quiet, "campaign: no progress");
  app.add_option("--csv", a.csv, "campaign: one row per fault combination");
  app.add_option("--json", a.json, "campaign: the coverage as JSON (- for stdout)");
  auto* fault = app.add_option("--fault", a.fault, "one scenario with this fault set (circuit.part:mode[+...])")
                    ->check(fault_set());
  app.add_option("--mode", a.mode, "--fault: the start mode (default autonomous)")
      ->check(fsd::app::one_of({"autonomous", "manual"}));
  app.add_option("--png", a.png, "--fault: plot the pressure traces")->needs(fault);
  app.add_option("--trace-csv", a.trace_csv, "--fault: write the pressure traces")->needs(fault);
}

std::string str(std::string_view s) { return std::string(s); }

// ---------------------------------------------------------------- campaign output
const char* kCountName[] = {"nominal", "single", "double", "triple", "quadruple"};

void print_coverage(const CampaignReport& r, std::size_t max_faults, std::ostream& out) {
  char line[256];
  out << "\nCoverage by fault count (detected = check-up or driving monitor; safe = undetected\n"
         "but the EBS met 10 m/s^2 / 200 ms throughout; unsafe = \"ready\" but it could not)\n";
  std::snprintf(line, sizeof line, "%-8s %8s %10s %9s %8s %8s %9s\n", "faults", "total",
                "check-up", "driving", "safe", "unsafe", "covered");
  out << line;
  for (std::size_t k = 1; k <= max_faults; ++k) {
    const Coverage& c = r.by_fault_count[k];
    std::snprintf(line, sizeof line, "%-8s %8zu %10zu %9zu %8zu %8zu %8.3f%%\n", kCountName[k],
                  c.total, c.detected_checkup, c.detected_driving, c.undetected_safe,
                  c.undetected_unsafe, 100.0 * c.covered_fraction());
    out << line;
  }
  out << "\nDetections per check-up step (autonomous sequence; vent_check = manual):\n";
  std::snprintf(line, sizeof line, "%-8s", "faults");
  out << line;
  for (int s = 0; s < static_cast<int>(CheckupStep::passed); ++s) {
    std::snprintf(line, sizeof line, " %11s", str(to_string(static_cast<CheckupStep>(s))).c_str());
    out << line;
  }
  out << "\n";
  for (std::size_t k = 1; k <= max_faults; ++k) {
    std::snprintf(line, sizeof line, "%-8s", kCountName[k]);
    out << line;
    for (int s = 0; s < static_cast<int>(CheckupStep::passed); ++s) {
      std::snprintf(line, sizeof line, " %11zu", r.detected_in_step[k][static_cast<std::size_t>(s)]);
      out << line;
    }
    out << "\n";
  }
  out << "\nCoverage by component (fault sets involving it: detected/safe/unsafe)\n";
  std::snprintf(line, sizeof line, "%-22s", "component");
  out << line;
  for (std::size_t k = 1; k <= max_faults; ++k) {
    std::snprintf(line, sizeof line, " %24s", kCountName[k]);
    out << line;
  }
  out << "\n";
  for (int c = 0; c < kNumCircuits; ++c)
    for (int p = 0; p < kNumParts; ++p) {
      std::snprintf(line, sizeof line, "%-22s",
                    component_name(static_cast<CircuitId>(c), static_cast<Part>(p)).c_str());
      out << line;
      for (std::size_t k = 1; k <= max_faults; ++k) {
        const Coverage& cc = r.by_component[k][static_cast<std::size_t>(c)][static_cast<std::size_t>(p)];
        char cell[64];
        std::snprintf(cell, sizeof cell, "%zu/%zu/%zu", cc.detected(), cc.undetected_safe,
                      cc.undetected_unsafe);
        std::snprintf(line, sizeof line, " %24s", cell);
        out << line;
      }
      out << "\n";
    }
}

/// Empty when the CSV was written and closed, else why not.
std::string write_csv(const CampaignReport& r, const std::string& path) {
  std::ofstream f(path);
  f << "faults,fault_count,overall,autonomous,autonomous_step,autonomous_reason,manual,"
       "manual_step,manual_reason,detect_time_s,stop_mean_decel_mps2,stop_reaction_s,"
       "manual_max_ebs_bar\n";
  for (const CombinationResult& x : r.results) {
    f << to_string(x.faults) << ',' << x.faults.size() << ',' << to_string(x.overall) << ','
      << to_string(x.autonomous) << ',' << to_string(x.autonomous_step) << ','
      << to_string(x.autonomous_reason) << ',' << to_string(x.manual) << ','
      << to_string(x.manual_step) << ',' << to_string(x.manual_reason) << ',';
    if (std::isfinite(x.detect_time_s)) f << x.detect_time_s;
    f << ',' << x.stop_mean_decel_mps2 << ',';
    if (std::isfinite(x.stop_reaction_s)) f << x.stop_reaction_s;
    f << ',' << x.manual_max_ebs_bar << '\n';
  }
  return fsd::app::close_checked(f, path);
}

int run_campaign_cmd(const Args& a) {
  CampaignOptions o;
  o.max_faults = a.max_faults;
  o.threads = a.threads;
  o.scenario.plant.tank_sensor_fitted = !a.one_sensor;
  std::size_t last_pct = 0;
  auto progress = [&](std::size_t done, std::size_t total) {
    if (a.quiet) return;
    const std::size_t pct = done * 100 / total;
    if (pct >= last_pct + 10 || done == total) {
      last_pct = pct;
      std::fprintf(stderr, "\r  %zu / %zu (%zu%%)", done, total, pct);
      if (done == total) std::fprintf(stderr, "\n");
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run_campaign(o, progress);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r) {
    std::cerr << "fsd-ebs: " << r.error().to_string() << "\n";
    return 1;
  }
  std::ostream& out = a.json == "-" ? std::cerr : std::cout;
  out << "EBS fault-injection campaign: " << r->results.size() << " fault sets x "
      << "(manual + autonomous start), " << (a.one_sensor ? "one pneumatic sensor" : "two pneumatic sensors")
      << " per circuit, " << secs << " s\n";
  print_coverage(*r, a.max_faults, out);
  out << "\nUndetected and unsafe combinations:\n";
  std::size_t n_unsafe = 0;
  fsd::app::Json unsafe_json = fsd::app::Json::array();
  for (const CombinationResult& x : r->results) {
    if (x.overall != Outcome::undetected_unsafe) continue;
    ++n_unsafe;
    out << "  " << to_string(x.faults) << "  (autonomous " << to_string(x.autonomous)
        << ", manual " << to_string(x.manual);
    if (x.autonomous == Outcome::undetected_unsafe)
      out << ", stop " << x.stop_mean_decel_mps2 << " m/s^2 reaction " << x.stop_reaction_s << " s";
    if (x.manual == Outcome::undetected_unsafe)
      out << ", EBS brakes " << x.manual_max_ebs_bar << " bar while driving manually";
    out << ")\n";
    unsafe_json.push_back(to_string(x.faults));
  }
  if (n_unsafe == 0) out << "  none\n";
  if (!a.csv.empty()) {
    if (const std::string why = write_csv(*r, a.csv); !why.empty()) {
      std::cerr << "fsd-ebs: " << why << "\n";
      return fsd::app::kExitOutput;
    }
    out << "\nwrote " << a.csv << "\n";
  }
  if (!a.json.empty()) {
    fsd::app::Json j;
    for (std::size_t k = 1; k <= a.max_faults; ++k) {
      const Coverage& c = r->by_fault_count[k];
      j[kCountName[k]] = {{"total", c.total},
                          {"detected", c.detected()},
                          {"detected_checkup", c.detected_checkup},
                          {"detected_driving", c.detected_driving},
                          {"safe", c.undetected_safe},
                          {"unsafe", c.undetected_unsafe}};
    }
    j["tank_sensor_fitted"] = !a.one_sensor;
    j["runtime_s"] = secs;
    j["undetected_unsafe"] = std::move(unsafe_json);
    if (a.json == "-") {
      std::cout << fsd::app::json_text(j) << "\n";
    } else {
      if (const std::string why = fsd::app::write_text_file(a.json, fsd::app::json_text(j) + "\n"); !why.empty()) {
        std::cerr << "fsd-ebs: " << why << "\n";
        return fsd::app::kExitOutput;
      }
      out << "wrote " << a.json << "\n";
    }
  }
  return 0;
}

// ---------------------------------------------------------------- single scenario plot
struct Panel {
  cv::Rect area;
  double t0, t1, y0, y1;
  cv::Point px(double t, double y) const {
    const double fx = (t - t0) / (t1 - t0), fy = (y - y0) / (y1 - y0);
    return {area.x + static_cast<int>(fx * area.width),
            area.y + area.height - static_cast<int>(std::clamp(fy, -0.02, 1.02) * area.height)};
  }
};

void draw_axes(cv::Mat& img, const Panel& p, const std::string& ylabel, double ystep, double tstep) {
  const cv::Scalar grid{225, 225, 225}, dark{40, 40, 40};
  for (double y = p.y0; y <= p.y1 + 1e-9; y += ystep) {
    cv::line(img, p.px(p.t0, y), p.px(p.t1, y), grid, 1);
    char b[32];
    std::snprintf(b, sizeof b, "%g", y);
    cv::putText(img, b, p.px(p.t0, y) + cv::Point(-45, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, dark, 1,
                cv::LINE_AA);
  }
  for (double t = p.t0; t <= p.t1 + 1e-9; t += tstep) {
    cv::line(img, p.px(t, p.y0), p.px(t, p.y1), grid, 1);
    char b[32];
    std::snprintf(b, sizeof b, "%g", t);
    cv::putText(img, b, p.px(t, p.y0) + cv::Point(-8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, dark, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, p.area, dark, 1);
  cv::putText(img, ylabel, {p.area.x + 8, p.area.y + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, dark, 1,
              cv::LINE_AA);
}

// Background bands per check-up step, named in the pneumatic panel where they are wide enough.
void draw_step_bands(cv::Mat& img, const ScenarioResult& r, const Panel& pn, const Panel& br) {
  const cv::Scalar band[] = {{250, 240, 230}, {235, 250, 235}, {235, 245, 255}, {245, 235, 250},
                             {230, 245, 250}, {240, 240, 250}, {248, 248, 248}, {225, 225, 255}};
  for (const Panel* p : {&pn, &br}) {
    std::size_t i = 0;
    while (i < r.trace.size()) {
      std::size_t j = i;
      while (j + 1 < r.trace.size() && r.trace[j + 1].step == r.trace[i].step) ++j;
      const auto s = static_cast<std::size_t>(r.trace[i].step);
      cv::rectangle(img, cv::Rect(p->px(r.trace[i].t_s, p->y1), p->px(r.trace[j].t_s, p->y0)),
                    band[std::min<std::size_t>(s, 7)], cv::FILLED);
      const std::string label = r.trace[i].step == CheckupStep::passed
                                    ? std::string(r.mode == StartMode::manual ? "manual driving" : "ready / driving (monitor)")
                                    : str(to_string(r.trace[i].step));
      if (p == &pn && r.trace[j].t_s - r.trace[i].t_s > 0.15)
        cv::putText(img, label, p->px(r.trace[i].t_s, p->y1) + cv::Point(3, 36),
                    cv::FONT_HERSHEY_SIMPLEX, 0.4, {90, 90, 90}, 1, cv::LINE_AA);
      i = j + 1;
    }
  }
}

bool plot(const ScenarioResult& r, const std::string& title, const std::string& path) {
  if (r.trace.empty()) return false;
  const int W = 1400, H = 900;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const double t1 = std::ceil(r.trace.back().t_s);
  Panel pn{{70, 80, W - 100, 330}, 0.0, t1, 0.0, 12.0};
  Panel br{{70, 480, W - 100, 330}, 0.0, t1, 0.0, 100.0};
  const double tstep = t1 > 20 ? 5.0 : t1 > 8 ? 1.0 : 0.5;
  draw_step_bands(img, r, pn, br);
  draw_axes(img, pn, "pneumatic pressure [bar] (truth; dots = sensors)", 2.0, tstep);
  draw_axes(img, br, "brake pressure [bar]", 20.0, tstep);
  struct Series {
    const char* name;
    cv::Scalar color;
  };
  const Series pneu[] = {{"tank", {200, 90, 20}}, {"line", {60, 160, 60}}, {"cylinder", {0, 140, 255}}};
  for (std::size_t c = 0; c < kNumCircuits; ++c) {
    const int thick = c == 0 ? 2 : 1;
    for (std::size_t k = 1; k < r.trace.size(); ++k) {
      const TraceSample& a = r.trace[k - 1];
      const TraceSample& b = r.trace[k];
      const double va[] = {a.truth[c].tank_bar, a.truth[c].supply_bar, a.truth[c].cylinder_bar};
      const double vb[] = {b.truth[c].tank_bar, b.truth[c].supply_bar, b.truth[c].cylinder_bar};
      for (int s = 0; s < 3; ++s)
        cv::line(img, pn.px(a.t_s, va[s]), pn.px(b.t_s, vb[s]), pneu[s].color, thick, cv::LINE_AA);
      cv::line(img, br.px(a.t_s, a.brake_bar[c]), br.px(b.t_s, b.brake_bar[c]),
               c == 0 ? cv::Scalar(40, 40, 220) : cv::Scalar(160, 60, 150), 2, cv::LINE_AA);
      if (k % 4 == 0 && std::isfinite(b.measured[c].line_bar))
        cv::circle(img, pn.px(b.t_s, b.measured[c].line_bar), c == 0 ? 1 : 2, {20, 100, 20}, cv::FILLED);
      if (k % 4 == 0 && std::isfinite(b.measured[c].tank_bar) && b.measured[c].tank_bar > 0.0)
        cv::circle(img, pn.px(b.t_s, b.measured[c].tank_bar), c == 0 ? 1 : 2, {120, 40, 0}, cv::FILLED);
      if (k % 4 == 0 && std::isfinite(b.measured[c].brake_bar))
        cv::circle(img, br.px(b.t_s, b.measured[c].brake_bar), 1, {60, 60, 60}, cv::FILLED);
    }
  }
  // Requirement line and monitor trigger.
  cv::line(img, br.px(0, 50.0), br.px(t1, 50.0), {0, 0, 180}, 1, cv::LINE_AA);
  cv::putText(img, "50 bar ~ 10 m/s^2", br.px(0, 50.0) + cv::Point(5, -5), cv::FONT_HERSHEY_SIMPLEX,
              0.4, {0, 0, 180}, 1, cv::LINE_AA);
  // EBS trigger: the monitor's, or the remote stop at the end of the simulated drive.
  for (const TraceSample& s : r.trace)
    if (s.monitor_triggered) {
      for (const Panel* p : {&pn, &br})
        cv::line(img, p->px(s.t_s, p->y0), p->px(s.t_s, p->y1), {0, 0, 255}, 2);
      const std::string why = std::isfinite(r.detect_time_s) ? "monitor: " + str(to_string(r.reason))
                                                             : std::string("remote stop");
      cv::putText(img, "EBS triggered (" + why + ")", pn.px(s.t_s, pn.y1) + cv::Point(5, 52),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 200}, 1, cv::LINE_AA);
      break;
    }
  cv::putText(img, title, {70, 40}, cv::FONT_HERSHEY_SIMPLEX, 0.75, {40, 40, 40}, 2, cv::LINE_AA);
  cv::putText(img, "time [s]", {W / 2 - 30, H - 40}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {40, 40, 40}, 1, cv::LINE_AA);
  int x = 70;
  const std::pair<std::string, cv::Scalar> legend[] = {
      {"tank", pneu[0].color}, {"line (valve inlet)", pneu[1].color}, {"cylinder", pneu[2].color},
      {"front brake", {40, 40, 220}}, {"rear brake", {160, 60, 150}},
      {"thick = front, thin = rear; red line = monitor trigger", {255, 255, 255}}};
  for (const auto& [name, col] : legend) {
    cv::circle(img, {x, H - 15}, 6, col, cv::FILLED);
    cv::putText(img, name, {x + 10, H - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {40, 40, 40}, 1, cv::LINE_AA);
    x += 20 + static_cast<int>(name.size()) * 9;
  }
  return cv::imwrite(path, img);
}

/// The scenario's traces as CSV; empty when written and closed, else why not.
std::string write_trace_csv(const ScenarioResult& r, const std::string& path) {
  std::ofstream f(path);
  f << "t_s,step,front_valve_energised,rear_valve_energised";
  for (const char* c : {"front", "rear"})
    for (const char* n : {"tank_bar", "inlet_bar", "outlet_bar", "supply_bar", "cylinder_bar",
                          "brake_bar", "meas_tank_bar", "meas_line_bar", "meas_brake_bar"})
      f << ',' << c << '_' << n;
  f << '\n';
  for (const TraceSample& s : r.trace) {
    f << s.t_s << ',' << to_string(s.step) << ',' << s.valves.energised[0] << ',' << s.valves.energised[1];
    for (std::size_t c = 0; c < kNumCircuits; ++c)
      f << ',' << s.truth[c].tank_bar << ',' << s.truth[c].inlet_bar << ',' << s.truth[c].outlet_bar << ','
        << s.truth[c].supply_bar << ',' << s.truth[c].cylinder_bar << ',' << s.brake_bar[c] << ','
        << s.measured[c].tank_bar << ',' << s.measured[c].line_bar << ',' << s.measured[c].brake_bar;
    f << '\n';
  }
  return fsd::app::close_checked(f, path);
}

/// Empty when every file the arguments name can be written (checked before any run).
std::string check_outputs(const Args& a) {
  for (const std::string* p : {&a.csv, &a.json, &a.png, &a.trace_csv}) {
    if (p->empty() || (p == &a.json && *p == "-")) continue;
    if (std::string why = fsd::app::check_output_file(*p); !why.empty()) return why;
  }
  return {};
}

int run_fault_cmd(const Args& a) {
  auto set = parse_fault_set(a.fault);
  if (!set) {
    std::cerr << "fsd-ebs: " << set.error().message() << "\n";
    return 2;
  }
  ScenarioOptions o;
  o.plant.tank_sensor_fitted = !a.one_sensor;
  o.trace_period_s = 0.005;
  o.drive_s = 5.0;  // enough to see the monitor at work; the campaign uses 30 s
  const StartMode mode = a.mode == "manual" ? StartMode::manual : StartMode::autonomous;
  auto r = run_scenario(o, *set, mode);
  if (!r) {
    std::cerr << "fsd-ebs: " << r.error().to_string() << "\n";
    return 1;
  }
  std::cout << "fault set: " << to_string(*set) << "\nstart mode: " << to_string(mode)
            << "\noutcome: " << to_string(r->outcome) << "\n";
  if (r->outcome == Outcome::detected_checkup)
    std::cout << "check-up failed in step " << to_string(r->failed_step) << ": "
              << to_string(r->reason) << " (" << to_string(r->circuit) << " circuit) at t = "
              << r->checkup_end_s << " s\n";
  else
    std::cout << "check-up passed at t = " << r->checkup_end_s << " s\n";
  if (std::isfinite(r->detect_time_s))
    std::cout << "monitor triggered at t = " << r->detect_time_s << " s: " << to_string(r->reason)
              << " (" << to_string(r->circuit) << ")\n";
  if (mode == StartMode::autonomous && r->outcome != Outcome::detected_checkup)
    std::cout << "EBS stop at ready: reaction " << r->stop_at_ready.reaction_s << " s, mean "
              << r->stop_at_ready.mean_decel_mps2 << " m/s^2; at end: reaction "
              << r->stop_at_end.reaction_s << " s, mean " << r->stop_at_end.mean_decel_mps2
              << " m/s^2\n";
  if (mode == StartMode::manual && r->outcome != Outcome::detected_checkup)
    std::cout << "max EBS brake pressure while driving manually: " << r->manual_max_ebs_bar << " bar\n";
  if (!a.trace_csv.empty()) {
    if (const std::string why = write_trace_csv(*r, a.trace_csv); !why.empty()) {
      std::cerr << "fsd-ebs: " << why << "\n";
      return fsd::app::kExitOutput;
    }
    std::cout << "wrote " << a.trace_csv << "\n";
  }
  if (a.png.empty()) return 0;
  const std::string title = "EBS " + str(to_string(mode)) + " start, " + to_string(*set) + ": " +
                            str(to_string(r->outcome)) +
                            (r->outcome == Outcome::detected_checkup
                                 ? " (" + str(to_string(r->failed_step)) + ", " + str(to_string(r->reason)) + ")"
                                 : "");
  if (!plot(*r, title, a.png)) {
    std::cerr << "fsd-ebs: cannot write " << a.png << "\n";
    return fsd::app::kExitOutput;
  }
  std::cout << "wrote " << a.png << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fsd-ebs: the emergency brake system's fault campaign and single fault scenarios", "fsd-ebs"};
  fsd::app::configure(app, kNotes);
  Args a;
  add_options(app, a);
  if (const auto rc = fsd::app::parse(app, argc, argv)) return *rc;
  if (const std::string why = check_outputs(a); !why.empty()) {
    std::cerr << "fsd-ebs: " << why << "\n";
    return fsd::app::kExitOutput;
  }
  try {
    return a.fault.empty() ? run_campaign_cmd(a) : run_fault_cmd(a);
  } catch (const std::exception& e) {
    std::cerr << "fsd-ebs: " << e.what() << "\n";
    return 1;
  }
}
