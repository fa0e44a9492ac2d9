#include "fsd/io/track_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "builtin_tracks.hpp"
#include "parse_error.hpp"
#include "readers.hpp"

namespace fsd::io {
namespace {

std::string located(std::string_view source, std::size_t line, const std::string& what) {
  // Appends instead of operator+ chains: GCC 12 -O3 reports a false -Wrestrict
  // on `"literal" + std::string` (GCC bug 105651).
  std::string s(source);
  if (line > 0) s.append(":").append(std::to_string(line));
  return s.append(": ").append(what);
}

double median_spacing(const std::vector<Coned>& cones) {
  std::vector<double> d;
  for (std::size_t i = 1; i < cones.size(); ++i)
    d.push_back((cones[i].position - cones[i - 1].position).norm());
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

bool boundary_closes(const std::vector<Coned>& cones) {
  if (cones.size() < 4) return false;
  const double gap = (cones.front().position - cones.back().position).norm();
  return gap <= 2.5 * median_spacing(cones);
}

/// Shortest decimal text that reads back to exactly the same double.
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::optional<std::string> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

namespace detail {
bool looks_closed(const Track& track) {
  return boundary_closes(track.of(ConeColor::blue)) && boundary_closes(track.of(ConeColor::yellow));
}
}  // namespace detail

std::optional<TrackFormat> detect_track_format(std::string_view content) {
  const auto lines = detail::nonblank_lines(content);
  if (lines.empty()) return std::nullopt;
  const std::string_view first = lines.front().text;
  if (first.starts_with("fsd_track,")) return TrackFormat::fsd_csv;  // version checked by the reader
  if (first.starts_with("tag,") && first.find(",x,y") != std::string_view::npos)
    return TrackFormat::eufs_csv;
  if (first.starts_with("cone_type,")) return TrackFormat::epfl_csv;
  for (const auto& line : lines) {
    if (line.text.starts_with("track:")) return TrackFormat::pacsim_yaml;
    if (line.text.starts_with("cones_left:") || line.text.starts_with("cones_right:"))
      return TrackFormat::fssim_yaml;
  }
  return std::nullopt;
}

Expected<Track> parse_track(std::string_view content, std::string_view source,
                            std::optional<std::string_view> epfl_centerline,
                            std::string_view centerline_source) {
  if (detail::trim(content).empty())
    return Status(StatusCode::parse_error, located(source, 0, "empty file"));
  const auto format = detect_track_format(content);
  if (!format) {
    const auto first = detail::nonblank_lines(content).front();
    std::string why = "not a track file (expected PacSim/fssim YAML, EUFS/EPFL CSV or fsd_csv)";
    if (first.text.starts_with("x,y,right_width,left_width"))
      why = "this is an EPFL centerline file; read the matching _cones.csv instead";
    return Status(StatusCode::parse_error, located(source, first.number, why));
  }
  try {
    Track track;
    switch (*format) {
      case TrackFormat::pacsim_yaml: track = detail::read_pacsim_yaml(content); break;
      case TrackFormat::fssim_yaml: track = detail::read_fssim_yaml(content); break;
      case TrackFormat::eufs_csv: track = detail::read_eufs_csv(content); break;
      case TrackFormat::epfl_csv: track = detail::read_epfl_csv(content, epfl_centerline); break;
      case TrackFormat::fsd_csv: track = detail::read_fsd_csv(content); break;
    }
    if (track.cone_count() == 0)
      return Status(StatusCode::parse_error, located(source, 0, "track has no cones"));
    if (track.name.empty()) {
      track.name = std::filesystem::path(std::string(source)).stem().string();
    }
    return track;
  } catch (const detail::CompanionParseError& e) {
    return Status(StatusCode::parse_error, located(centerline_source, e.line, e.what()));
  } catch (const detail::ParseError& e) {
    return Status(StatusCode::parse_error, located(source, e.line, e.what()));
  }
}

Expected<Track> read_track(const std::filesystem::path& path) {
  const auto content = read_file(path);
  if (!content) return Status(StatusCode::not_found, path.string() + ": cannot open file");
  std::optional<std::string> centerline;
  const std::string name = path.filename().string();
  const std::string suffix = "_cones.csv";
  if (name.size() > suffix.size() && name.ends_with(suffix)) {
    const auto cl = path.parent_path() /
                    (name.substr(0, name.size() - suffix.size()) + "_center_line.csv");
    if (std::filesystem::exists(cl)) {
      centerline = read_file(cl);
      if (!centerline) return Status(StatusCode::not_found, cl.string() + ": cannot open file");
      return parse_track(*content, path.string(), *centerline, cl.string());
    }
  }
  return parse_track(*content, path.string());
}

std::string format_track(const Track& t) {
  std::string out;
  out += std::string(detail::kFsdCsvMagic) + "\n";
  out += "# fsd canonical track format, see docs/track-format.md\n";
  if (!t.name.empty()) out += "name," + t.name + "\n";
  out += std::string("closed,") + (t.closed ? "1" : "0") + "\n";
  out += "start," + num(t.start.x) + "," + num(t.start.y) + "," + num(t.start.yaw) + "\n";
  for (ConeColor color : kAllConeColors) {
    for (const Coned& c : t.of(color)) {
      out += "cone," + std::string(to_string(color)) + "," + num(c.position.x()) + "," +
             num(c.position.y()) + "," + num(c.covariance(0, 0)) + "," + num(c.covariance(0, 1)) +
             "," + num(c.covariance(1, 1));
      if (c.belief.total() > 0.0f)
        for (float m : c.belief.mass) out.append(",").append(num(m));
      out += "\n";
    }
  }
  for (const auto& p : t.virtual_boundary) out += "virtual," + num(p.x()) + "," + num(p.y()) + "\n";
  for (const auto& l : t.timekeeping)
    out += "timekeeping," + num(l.a.x()) + "," + num(l.a.y()) + "," + num(l.b.x()) + "," +
           num(l.b.y()) + "\n";
  if (t.centerline)
    for (const auto& p : *t.centerline)
      out += "centerline," + num(p.x) + "," + num(p.y) + "," + num(p.width_left_m) + "," +
             num(p.width_right_m) + "\n";
  return out;
}

Status write_track(const Track& track, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status(StatusCode::not_found, path.string() + ": cannot open for writing");
  out << format_track(track);
  out.flush();
  if (!out) return Status(StatusCode::internal, path.string() + ": write failed");
  return {};
}

const std::vector<std::string>& builtin_track_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& b : detail::builtin_tracks()) n.emplace_back(b.name);
    return n;
  }();
  return names;
}

Expected<Track> builtin_track(std::string_view name) {
  for (const auto& b : detail::builtin_tracks())
    if (b.name == name) {
      auto t = parse_track(b.content, std::string("builtin:") + std::string(b.name));
      if (t) t->name = std::string(b.name);
      return t;
    }
  std::string avail;
  for (const auto& n : builtin_track_names()) avail += (avail.empty() ? "" : ", ") + n;
  return Status(StatusCode::not_found,
                "no built-in track '" + std::string(name) + "' (available: " + avail + ")");
}

}  // namespace fsd::io
