// fsd-track: inspect, convert and plot track files.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "canvas.hpp"
#include "fsd/io/track_io.hpp"
#include "fsd/planning/centerline.hpp"
#include "fsd/sim/track_generator.hpp"
#include "fsd/sim/track_rules.hpp"
#include "json_writer.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;  // could not write output
constexpr int kExitBadInput = 2; // unreadable or malformed track file
constexpr int kExitRules = 3;      // track violates the rules / centerline not found
constexpr int kExitUsage = 64;

const char* kUsage =
    "usage: fsd-track info [FILE] [--json]\n"
    "       fsd-track convert IN OUT        (OUT is written in fsd's canonical format)\n"
    "       fsd-track plot [FILE] -o OUT.png\n"
    "       fsd-track check [FILE]            FS track rules (exit 3 when violated)\n"
    "       fsd-track generate SEED OUT       random rules-compliant closed track\n"
    "       fsd-track centerline [FILE] [--json] [-o OUT.png]   gate-tree centerline search\n"
    "FILE is a PacSim/fssim YAML, EUFS/EPFL CSV or fsd_csv track, or builtin:NAME\n"
    "(builtin: FSG19, acceleration, skidpad). Without FILE: builtin:FSG19.\n"
    "Exit codes: 0 ok, 1 output not written, 2 bad track file, 3 rules violated or\n"
    "no centerline found, 64 usage error.\n";

int usage(const std::string& why) {
  std::cerr << "fsd-track: " << why << "\n" << kUsage;
  return kExitUsage;
}

fsd::Expected<fsd::Track> load(const std::string& arg) {
  if (arg.empty()) return fsd::io::builtin_track("FSG19");
  if (arg.rfind("builtin:", 0) == 0) return fsd::io::builtin_track(arg.substr(8));
  return fsd::io::read_track(arg);
}

struct Args {
  std::string command;
  std::vector<std::string> positional;
  bool json = false;
  std::string output;
};

int info(const fsd::Track& t, bool json) {
  using fsd::ConeColor;
  const auto [wmin, wmax] = t.lane_width_range_m();
  if (json) {
    fsd::app::JsonObject o;
    o.add("name", t.name);
    for (ConeColor c : fsd::kAllConeColors) o.add(fsd::to_string(c), t.count(c));
    o.add("closed", t.closed)
        .add("left_length_m", t.left_length_m())
        .add("right_length_m", t.right_length_m())
        .add("min_width_m", wmin)
        .add("max_width_m", wmax)
        .add("virtual_boundary_points", t.virtual_boundary.size())
        .add("timekeeping_lines", t.timekeeping.size())
        .add("has_centerline", t.centerline.has_value());
    std::cout << o.str() << "\n";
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
  fsd::app::Canvas canvas(box);
  canvas.grid(10.0);
  canvas.track(t);
  canvas.scale_bar();
  canvas.title(t.name + (t.closed ? " (closed loop)" : " (open)") + " - " +
               std::to_string(t.cone_count()) + " cones");
  canvas.legend({{"blue (left)", fsd::app::colors::blue},
                 {"yellow (right)", fsd::app::colors::yellow},
                 {"orange", fsd::app::colors::orange},
                 {"start pose", fsd::app::colors::red},
                 {"timekeeping", fsd::app::colors::green}});
  if (!canvas.save(out)) {
    std::cerr << "fsd-track: cannot write " << out << "\n";
    return kExitFailure;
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
    std::string pts = "[";
    for (std::size_t i = 0; i < cl->points.size(); ++i) {
      fsd::app::JsonObject p;
      pts += (i ? ", " : "") + std::string("[") + std::to_string(cl->points[i].x()) + ", " +
             std::to_string(cl->points[i].y()) + "]";
    }
    fsd::app::JsonObject o;
    o.add("status", std::string(fsd::planning::to_string(cl->outcome))).add("closed", cl->closed)
        .add("gates", cl->gates.size()).add("length_m", length).raw("points", pts + "]");
    std::cout << o.str() << "\n";
  } else {
    std::printf("%s: %s, %zu gates, %s, centerline %.1f m\n", t.name.c_str(),
                std::string(fsd::planning::to_string(cl->outcome)).c_str(), cl->gates.size(),
                cl->closed ? "closed lap" : "open", length);
  }
  if (!png.empty()) {
    fsd::BoundingBox box = t.bounding_box();
    fsd::app::Canvas canvas(box);
    canvas.grid(10.0);
    canvas.track(t);
    for (const auto& g : cl->gates) canvas.line(g.a, g.b, fsd::app::colors::grey, 1);
    canvas.polyline(cl->points, fsd::app::colors::purple, 2, cl->closed);
    canvas.scale_bar();
    canvas.title(t.name + " - gate-tree centerline (" + std::to_string(cl->gates.size()) + " gates)");
    canvas.legend({{"centerline", fsd::app::colors::purple}, {"gates", fsd::app::colors::grey}});
    if (!canvas.save(png)) {
      std::cerr << "fsd-track: cannot write " << png << "\n";
      return kExitFailure;
    }
  }
  return cl->closed || !t.closed ? kExitOk : kExitRules;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (argc < 2) return usage("missing command");
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--json") a.json = true;
    else if (s == "-o" || s == "--output") {
      if (++i >= argc) return usage("-o needs a file name");
      a.output = argv[i];
    } else if (s == "-h" || s == "--help") {
      std::cout << kUsage;
      return kExitOk;
    } else if (s.rfind("-", 0) == 0) return usage("unknown option '" + s + "'");
    else a.positional.push_back(s);
  }
  if (a.command == "-h" || a.command == "--help" || a.command == "help") {
    std::cout << kUsage;
    return kExitOk;
  }
  const bool known = a.command == "info" || a.command == "plot" || a.command == "convert" ||
                     a.command == "check" || a.command == "generate" || a.command == "centerline";
  if (!known) return usage("unknown command '" + a.command + "'");
  const std::size_t max_pos = a.command == "convert" || a.command == "generate" ? 2 : 1;
  if (a.positional.size() > max_pos) return usage("too many arguments");
  if (a.command == "convert" && a.positional.size() != 2) return usage("convert needs IN and OUT");
  if (a.command == "generate") {
    if (a.positional.size() != 2) return usage("generate needs SEED and OUT");
    char* end = nullptr;
    const unsigned long long seed = std::strtoull(a.positional[0].c_str(), &end, 10);
    if (a.positional[0].empty() || *end != '\0') return usage("SEED must be a non-negative integer");
    auto t = fsd::sim::generate_track(seed);
    if (!t) {
      std::cerr << "fsd-track: " << t.error().message() << "\n";
      return kExitFailure;
    }
    t->name = "generated-" + a.positional[0];
    const fsd::Status s = fsd::io::write_track(*t, a.positional[1]);
    if (!s.ok()) {
      std::cerr << "fsd-track: " << s.message() << "\n";
      return kExitFailure;
    }
    return kExitOk;
  }
  if (a.command == "plot" && a.output.empty()) return usage("plot needs -o OUT.png");

  const auto track = load(a.positional.empty() ? "" : a.positional[0]);
  if (!track) {
    std::cerr << "fsd-track: " << track.error().message() << "\n";
    return kExitBadInput;
  }
  if (a.command == "info") return info(*track, a.json);
  if (a.command == "plot") return plot(*track, a.output);
  if (a.command == "check") return check(*track);
  if (a.command == "centerline") return centerline(*track, a.json, a.output);
  const fsd::Status s = fsd::io::write_track(*track, a.positional[1]);
  if (!s.ok()) {
    std::cerr << "fsd-track: " << s.message() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}
