// SPDX-License-Identifier: MIT
// fsd-track: inspect, convert and plot track files.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/planning/centerline.hpp"
#include "fsd/planning/reference_lines.hpp"
#include "fsd/plot/canvas.hpp"
#include "fsd/sim/scenario.hpp"
#include "fsd/sim/track_families.hpp"
#include "fsd/sim/track_generator.hpp"
#include "fsd/sim/track_rules.hpp"
#include "json.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;   // the generator or the planner failed
constexpr int kExitBadInput = 2;  // unreadable or malformed track file
constexpr int kExitOutput = fsd::app::kExitOutput;  // an output that cannot be written
constexpr int kExitRules = 3;     // track violates the rules / centerline not found

// Coordinates in the JSON keep the resolution the tools print them with (plan-local mm,
// raceline 0.1 mm, centerline 1 um): a number per point, not 17 digits of noise.
double rounded(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}
fsd::app::Json rounded_point(const Eigen::Vector2d& p, int decimals) {
  return fsd::app::Json::array({rounded(p.x(), decimals), rounded(p.y(), decimals)});
}

// What FILE may be and what the exit codes mean (printed after the command list).
const char* kNotes =
    "FILE is a PacSim/fssim YAML, EUFS/EPFL CSV or fsd_csv track, or builtin:NAME\n"
    "(builtin: FSG19, acceleration, skidpad). Without FILE: builtin:FSG19.\n"
    "plan-local's POSES.csv: a header with columns x,y,heading [rad]; others ignored.\n"
    "Exit codes: 0 ok, 1 the generator or planner failed, 2 usage error, bad track file or\n"
    "an output that cannot be written (checked before the work), 3 rules violated, no\n"
    "centerline found or (raceline) an open track.\n";

fsd::Expected<fsd::Track> load(const std::string& arg) {
  if (arg.empty()) return fsd::io::builtin_track("FSG19");
  if (arg.rfind("builtin:", 0) == 0) return fsd::io::builtin_track(arg.substr(8));
  auto file = fsd::io::read_track_file(arg);
  if (!file) return file.error();
  for (const auto& w : file->warnings) std::cerr << "fsd-track: warning: " << w << "\n";
  return std::move(file->track);
}

struct Args {
  std::string command;
  std::string file;            // the track; empty: builtin:FSG19
  std::string out;             // convert, generate: OUT
  std::string seed;            // generate: the layout, a generator seed or generated:FAMILY:SEED
  bool json = false;
  std::string output;
  std::string poses;           // plan-local
  double range_m = 20.0;       // plan-local
  double fov_deg = 125.0;      // plan-local
  bool colour_blind = false;   // plan-local
};

struct PoseRow {
  int line = 0;
  fsd::Pose2d pose;
};

// Reads the x, y, heading columns (by header name) of a poses CSV; *why names the file,
// line and problem on failure.
bool read_poses(const std::string& path, std::vector<PoseRow>* out, std::string* why) {
  std::ifstream in(path);
  if (!in) {
    *why = path + ": cannot open";
    return false;
  }
  std::string line;
  if (!std::getline(in, line)) {
    *why = path + ": empty file (expected a header with x,y,heading)";
    return false;
  }
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) {
      const auto a = c.find_first_not_of(" \t\r"), b = c.find_last_not_of(" \t\r");
      cells.push_back(a == std::string::npos ? std::string() : c.substr(a, b - a + 1));
    }
    return cells;
  };
  const std::vector<std::string> header = split(line);
  int col[3] = {-1, -1, -1};
  const char* names[3] = {"x", "y", "heading"};
  for (std::size_t i = 0; i < header.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (header[i] == names[k]) col[k] = static_cast<int>(i);
  for (int k = 0; k < 3; ++k)
    if (col[k] < 0) {
      *why = path + ":1: header has no column '" + names[k] + "' (need x,y,heading)";
      return false;
    }
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split(line);
    double v[3];
    for (int k = 0; k < 3; ++k) {
      const auto c = static_cast<std::size_t>(col[k]);
      if (c >= cells.size()) {
        *why = path + ":" + std::to_string(n) + ": missing column '" + names[k] + "'";
        return false;
      }
      char* end = nullptr;
      v[k] = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || *end != '\0' || !std::isfinite(v[k])) {
        *why = path + ":" + std::to_string(n) + ": '" + names[k] + "' is not a finite number: '" +
               cells[c] + "'";
        return false;
      }
    }
    out->push_back({n, fsd::Pose2d{v[0], v[1], v[2]}});
  }
  return true;
}

int plan_local(const fsd::Track& t, const Args& a) {
  std::vector<PoseRow> poses;
  std::string why;
  if (!read_poses(a.poses, &poses, &why)) {
    std::cerr << "fsd-track: " << why << "\n";
    return kExitBadInput;
  }
  fsd::planning::LocalViewOptions view;
  view.range_m = a.range_m;
  view.fov_rad = fsd::deg_to_rad(a.fov_deg);
  view.colour_blind = a.colour_blind;
  if (!view.valid(&why)) {
    std::cerr << "fsd-track: plan-local: " << why << "\n";
    return fsd::app::kExitUsage;
  }
  auto planner = fsd::planning::GateTreePlanner::create();
  if (!planner) {
    std::cerr << "fsd-track: " << planner.error().message() << "\n";
    return kExitFailure;
  }
  const std::vector<fsd::Coned> cones = fsd::planning::all_cones(t);
  std::vector<fsd::Coned> seen;
  int ok = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const fsd::Pose2d& pose = poses[i].pose;
    fsd::planning::select_local_view(cones, pose, view, &seen);
    const auto t0 = std::chrono::steady_clock::now();
    const fsd::planning::SearchResult r = planner->search(seen, fsd::Pose2d{});
    const auto t1 = std::chrono::steady_clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    ok += r.ok();
    if (a.json) {
      fsd::app::Json pts = fsd::app::Json::array();
      for (const auto& p : r.path) pts.push_back(rounded_point(pose.transform(p.position), 3));
      const fsd::app::Json o = {{"i", i}, {"status", fsd::planning::to_string(r.outcome)},
                                {"cones", seen.size()}, {"points", std::move(pts)}, {"time_us", us}};
      std::cout << fsd::app::json_text(o) << "\n";
    } else {
      std::printf("pose %zu (line %d): %s, %zu cones in view, %zu gates, %.1f m, %.1f us\n", i,
                  poses[i].line, std::string(fsd::planning::to_string(r.outcome)).c_str(), seen.size(),
                  r.gate_count(), r.length_m, us);
    }
  }
  if (!a.json) std::printf("%d of %zu poses gave a path\n", ok, poses.size());
  return kExitOk;
}

int info(const fsd::Track& t, bool json) {
  using fsd::ConeColor;
  const auto [wmin, wmax] = t.lane_width_range_m();
  if (json) {
    fsd::app::Json o;
    o["name"] = t.name;
    for (ConeColor c : fsd::kAllConeColors) o[std::string(fsd::to_string(c))] = t.count(c);
    o["closed"] = t.closed;
    o["left_length_m"] = t.left_length_m();
    o["right_length_m"] = t.right_length_m();
    o["min_width_m"] = wmin;
    o["max_width_m"] = wmax;
    o["virtual_boundary_points"] = t.virtual_boundary.size();
    o["timekeeping_lines"] = t.timekeeping.size();
    o["has_centerline"] = t.centerline.has_value();
    std::cout << fsd::app::json_text(o) << "\n";
    return kExitOk;
  }
  std::printf("track          %s (%s)\n", t.name.c_str(), t.closed ? "closed loop" : "open");
  for (ConeColor c : fsd::kAllConeColors)
    std::printf("%-14s %zu\n", std::string(fsd::to_string(c)).c_str(), t.count(c));
  std::printf("left boundary  %.1f m\nright boundary %.1f m\nlane width     %.2f .. %.2f m\n",
              t.left_length_m(), t.right_length_m(), wmin, wmax);
  std::printf("start pose     x %.2f m, y %.2f m, yaw %.3f rad\n", t.start.x, t.start.y, t.start.yaw);
  std::printf("timekeeping    %zu line(s); virtual boundary points %zu; centerline %s\n",
              t.timekeeping.size(), t.virtual_boundary.size(),
              t.centerline ? (std::to_string(t.centerline->size()) + " points").c_str() : "none");
  return kExitOk;
}

int plot(const fsd::Track& t, const std::string& out) {
  fsd::BoundingBox box = t.bounding_box();
  box.extend(t.start.translation());
  fsd::plot::Canvas canvas(box);
  canvas.grid(10.0);
  canvas.track(t);
  canvas.scale_bar();
  canvas.title(t.name + (t.closed ? " (closed loop)" : " (open)") + " - " +
               std::to_string(t.cone_count()) + " cones");
  canvas.legend({{"blue (left)", fsd::plot::colors::blue},
                 {"yellow (right)", fsd::plot::colors::yellow},
                 {"orange", fsd::plot::colors::orange},
                 {"start pose", fsd::plot::colors::red},
                 {"timekeeping", fsd::plot::colors::green}});
  if (!canvas.save(out)) {
    std::cerr << "fsd-track: cannot write " << out << "\n";
    return kExitOutput;
  }
  return kExitOk;
}

int check(const fsd::Track& t) {
  const auto report = fsd::sim::check_track_rules(t);
  if (!report) {
    std::cerr << "fsd-track: " << report.error().message() << "\n";
    return kExitBadInput;
  }
  std::printf("%s: %s\n", t.name.c_str(), report->summary().c_str());
  std::printf("lap %.1f m, narrowest lane %.2f m, largest cone gap %.2f m, longest straight %.1f m, "
              "smallest outside turn diameter %.1f m\n",
              report->lap_length_m, report->min_lane_width_m, report->max_cone_gap_m,
              report->longest_straight_m, report->min_outside_diameter_m);
  return report->ok() ? kExitOk : kExitRules;
}

int centerline(const fsd::Track& t, bool json, const std::string& png) {
  const auto cl = fsd::planning::compute_track_centerline(t);
  if (!cl) {
    std::cerr << "fsd-track: " << cl.error().to_string() << "\n";
    return kExitRules;
  }
  double length = 0.0;
  for (std::size_t i = 1; i < cl->points.size(); ++i) length += (cl->points[i] - cl->points[i - 1]).norm();
  if (json) {
    fsd::app::Json pts = fsd::app::Json::array();
    for (const Eigen::Vector2d& p : cl->points) pts.push_back(rounded_point(p, 6));
    const fsd::app::Json o = {{"status", fsd::planning::to_string(cl->outcome)}, {"closed", cl->closed},
                              {"gates", cl->gates.size()}, {"length_m", length}, {"points", std::move(pts)}};
    std::cout << fsd::app::json_text(o) << "\n";
  } else {
    std::printf("%s: %s, %zu gates, %s, centerline %.1f m\n", t.name.c_str(),
                std::string(fsd::planning::to_string(cl->outcome)).c_str(), cl->gates.size(),
                cl->closed ? "closed lap" : "open", length);
  }
  if (!png.empty()) {
    fsd::BoundingBox box = t.bounding_box();
    fsd::plot::Canvas canvas(box);
    canvas.grid(10.0);
    canvas.track(t);
    for (const auto& g : cl->gates) canvas.line(g.a, g.b, fsd::plot::colors::grey, 1);
    canvas.polyline(cl->points, fsd::plot::colors::purple, 2, cl->closed);
    canvas.scale_bar();
    canvas.title(t.name + " - gate-tree centerline (" + std::to_string(cl->gates.size()) + " gates)");
    canvas.legend({{"centerline", fsd::plot::colors::purple}, {"gates", fsd::plot::colors::grey}});
    if (!canvas.save(png)) {
      std::cerr << "fsd-track: cannot write " << png << "\n";
      return kExitOutput;
    }
  }
  return cl->closed || !t.closed ? kExitOk : kExitRules;
}

/// A line's points as {"x": [...], "y": [...]}, to 0.1 mm.
fsd::app::Json line_json(const std::vector<Eigen::Vector2d>& points) {
  fsd::app::Json x = fsd::app::Json::array(), y = fsd::app::Json::array();
  for (const Eigen::Vector2d& p : points) {
    x.push_back(rounded(p.x(), 4));
    y.push_back(rounded(p.y(), 4));
  }
  return {{"x", std::move(x)}, {"y", std::move(y)}};
}

// The minimum-curvature and minimum-time lines of a closed track (fsd::planning::reference_lines)
// on the simulator's centerline, for the default car.
int raceline(const fsd::Track& t, bool json) {
  const fsd::VehicleParams car;
  const auto sc = fsd::sim::make_scenario(t, fsd::sim::Discipline::trackdrive, car);
  if (!sc) {
    std::cerr << "fsd-track: raceline: " << sc.error().message() << "\n";
    return kExitRules;
  }
  const auto lines = fsd::planning::reference_lines(sc->path->points(), sc->track.positions(fsd::ConeColor::blue),
                                                    sc->track.positions(fsd::ConeColor::yellow), car);
  if (!lines) {
    std::cerr << "fsd-track: raceline: " << lines.error().message() << "\n";
    return kExitFailure;
  }
  const double mc = lines->min_curvature.profile.lap_s, mt = lines->min_time.profile.lap_s;
  if (json) {
    const fsd::app::Json o = {{"track", t.name}, {"min_curvature_lap_s", mc}, {"min_time_lap_s", mt},
                              {"centerline_lap_s", sc->profile.flying_lap_s},
                              {"min_curvature", line_json(lines->min_curvature.points)},
                              {"min_time", line_json(lines->min_time.points)}};
    std::cout << fsd::app::json_text(o) << "\n";
  } else {
    std::printf("%s: minimum curvature %.3f s, minimum time %.3f s (centerline %.3f s; QSS flying laps, default car)\n",
                t.name.c_str(), mc, mt, sc->profile.flying_lap_s);
  }
  return kExitOk;
}

}  // namespace

namespace {

/// The file the command writes (OUT or -o), empty for none.
std::string output_of(const Args& a) {
  if (a.command == "convert" || a.command == "generate") return a.out;
  return a.command == "plot" || a.command == "centerline" ? a.output : "";
}

int generate(const Args& a) {
  const bool family = a.seed.rfind("generated:", 0) == 0;
  auto t = family ? fsd::sim::generated_track(a.seed) : fsd::sim::generate_track(std::stoull(a.seed));
  if (!t) {
    std::cerr << "fsd-track: " << t.error().message() << "\n";
    return kExitFailure;
  }
  if (!family) t->name = "generated-" + a.seed;
  const fsd::Status s = fsd::io::write_track(*t, a.out);
  if (!s.ok()) {
    std::cerr << "fsd-track: " << s.message() << "\n";
    return kExitOutput;
  }
  return kExitOk;
}

// generate's SEED: a non-negative integer, or one layout of a track family.
CLI::Validator seed_or_family() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        if (v.rfind("generated:", 0) == 0) return {};
        char* end = nullptr;
        errno = 0;
        (void)std::strtoull(v.c_str(), &end, 10);
        if (v.empty() || v[0] == '-' || errno != 0 || *end != '\0')
          return "must be a non-negative integer or generated:FAMILY:SEED, got '" + v + "'";
        return {};
      },
      "SEED");
}

// One subcommand per command; each takes the options it uses.
void add_commands(CLI::App& app, Args& a) {
  const char* file_help = "the track (default builtin:FSG19)";
  auto* info = app.add_subcommand("info", "cones, length and width of a track");
  info->add_option("FILE", a.file, file_help);
  info->add_flag("--json", a.json, "as JSON");
  auto* convert = app.add_subcommand("convert", "write IN in fsd's canonical format to OUT");
  convert->add_option("IN", a.file, "the track")->required();
  convert->add_option("OUT", a.out, "the file to write")->required();
  auto* plot = app.add_subcommand("plot", "cones in their colours, start pose, centerline, scale bar");
  plot->add_option("FILE", a.file, file_help);
  plot->add_option("-o,--output", a.output, "OUT.png")->required();
  auto* check = app.add_subcommand("check", "FS track rules (exit 3 when violated)");
  check->add_option("FILE", a.file, file_help);
  auto* gen = app.add_subcommand("generate", "a random rules-compliant closed track, or one layout of a track family");
  gen->add_option("SEED", a.seed, "SEED or generated:FAMILY:SEED (docs/sim-tracks.md)")->required()->check(seed_or_family());
  gen->add_option("OUT", a.out, "the file to write")->required();
  auto* cl = app.add_subcommand("centerline", "gate-tree centerline search");
  cl->add_option("FILE", a.file, file_help);
  cl->add_flag("--json", a.json, "as JSON");
  cl->add_option("-o,--output", a.output, "OUT.png: plot it");
  auto* local = app.add_subcommand("plan-local", "plan on the cones seen from each pose");
  local->add_option("FILE", a.file, file_help);
  local->add_option("--poses", a.poses, "POSES.csv")->required();
  local->add_option("--range-m", a.range_m, "sensor range [m] (default 20)")
      ->check(fsd::app::number_in(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                                  "a finite number"));
  local->add_option("--fov-deg", a.fov_deg, "field of view [deg] (default 125)")
      ->check(fsd::app::number_in(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                                  "a finite number"));
  local->add_flag("--colour-blind,--color-blind", a.colour_blind, "cones without their colour");
  local->add_flag("--json", a.json, "as JSON");
  auto* race = app.add_subcommand("raceline", "minimum-curvature and minimum-time lap times for the default car");
  race->add_option("FILE", a.file, file_help);
  race->add_flag("--json", a.json, "both lines as x, y arrays too");
  app.add_subcommand("help", "this text");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fsd-track: read, check, convert, plot and generate tracks; centerline and raceline", "fsd-track"};
  fsd::app::configure(app, kNotes);
  Args a;
  add_commands(app, a);
  if (const auto rc = fsd::app::parse(app, argc, argv)) return *rc;
  a.command = app.get_subcommands().front()->get_name();
  if (a.command == "help") {
    std::cout << app.help();
    return kExitOk;
  }
  if (const std::string out = output_of(a); !out.empty())
    if (const std::string why = fsd::app::check_output_file(out); !why.empty()) {
      std::cerr << "fsd-track: " << why << "\n";
      return kExitOutput;
    }
  if (a.command == "generate") return generate(a);
  const auto track = load(a.file);
  if (!track) {
    std::cerr << "fsd-track: " << track.error().message() << "\n";
    return kExitBadInput;
  }
  if (a.command == "info") return info(*track, a.json);
  if (a.command == "plot") return plot(*track, a.output);
  if (a.command == "check") return check(*track);
  if (a.command == "centerline") return centerline(*track, a.json, a.output);
  if (a.command == "plan-local") return plan_local(*track, a);
  if (a.command == "raceline") return raceline(*track, a.json);
  const fsd::Status s = fsd::io::write_track(*track, a.out);
  if (!s.ok()) {
    std::cerr << "fsd-track: " << s.message() << "\n";
    return kExitOutput;
  }
  return kExitOk;
}
