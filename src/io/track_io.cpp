// SPDX-License-Identifier: MIT
#include "fsd/io/track_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "builtin_tracks.hpp"
#include "fsd/core/boundary_order.hpp"
#include "fsd/core/duplicate_cones.hpp"
#include "fsd/core/start_pose.hpp"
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

/// The cones idx of `cones`, in that order, end near where they start.
bool boundary_closes(const std::vector<Coned>& cones, const std::vector<std::size_t>& idx) {
  if (idx.size() < 4) return false;
  std::vector<double> d;
  d.reserve(idx.size());
  for (std::size_t k = 1; k < idx.size(); ++k) d.push_back((cones[idx[k]].position - cones[idx[k - 1]].position).norm());
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double gap = (cones[idx.front()].position - cones[idx.back()].position).norm();
  return gap <= 2.5 * d[d.size() / 2];
}

std::optional<std::string> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return ss.str();
}

detail::ReadTrack read_format(TrackFormat format, std::string_view content,
                              std::optional<std::string_view> epfl_centerline, const GeometryLimits& limits) {
  switch (format) {
    case TrackFormat::pacsim_yaml: return detail::read_pacsim_yaml(content, limits);
    case TrackFormat::fssim_yaml: return detail::read_fssim_yaml(content, limits);
    case TrackFormat::eufs_csv: return detail::read_eufs_csv(content, limits);
    case TrackFormat::epfl_csv: return detail::read_epfl_csv(content, epfl_centerline, limits);
    case TrackFormat::fsd_csv: return detail::read_fsd_csv(content, limits);
  }
  return {};
}

/// One warning for all cones listed twice, naming the first few lines.
void warn_duplicates(const detail::ReadTrack& r, const GeometryLimits& limits, std::string_view source,
                     std::vector<std::string>& out) {
  const auto dups = find_duplicate_cones(r.track, limits.duplicate_distance_m);
  if (dups.empty()) return;
  std::string w = std::to_string(dups.size()) + " cone" + (dups.size() == 1 ? " is" : "s are") +
                  " listed twice (same class within " + fsd::detail::format_number(limits.duplicate_distance_m) +
                  " m of an earlier one), e.g.";
  for (std::size_t k = 0; k < dups.size() && k < 3; ++k) {
    const auto& lines = r.cone_lines[static_cast<std::size_t>(dups[k].color)];
    w += (k ? ", " : " ") + std::string("line ") + std::to_string(lines[dups[k].index]) + " repeats line " +
         std::to_string(lines[dups[k].original]);
  }
  out.push_back(located(source, 0, w + "; the simulator and the rules checker merge them"));
}

/// What the reader assumed, as warnings, and the derived values it assumed them for.
void complete(detail::ReadTrack& r, TrackFormat format, bool has_centerline_file, const GeometryLimits& limits,
              std::string_view source, std::vector<std::string>& out) {
  Track& t = r.track;
  const BoundaryLists lists = boundary_lists(t, limits.duplicate_distance_m);
  if (!r.has_closed_flag) t.closed = detail::looks_closed(t, lists);
  warn_duplicates(r, limits, source, out);
  if (format == TrackFormat::epfl_csv && !has_centerline_file) {
    std::string expected = std::filesystem::path(std::string(source)).filename().string();
    if (expected.ends_with("_cones.csv")) expected = expected.substr(0, expected.size() - 10) + "_center_line.csv";
    else expected = "<name>_center_line.csv beside <name>_cones.csv";
    out.push_back(located(source, 0, "no EPFL centerline file (" + expected +
                                         "): the track has no centerline; the simulator derives one from the cones"));
  }
  if (!r.has_start) {
    if (const auto d = derive_start_pose(t, StartPoseOptions{}, &lists)) {
      t.start = d->pose;
      out.push_back(located(source, 0, "the file gives no start pose; using one " + d->how));
    } else {
      out.push_back(located(source, 0,
                            "the file gives no start pose and has no blue and yellow cone to derive one from: "
                            "the car starts at (0, 0) facing +x"));
    }
  }
  for (const auto& [line, text] : r.warnings) out.push_back(located(source, line, text));
}

}  // namespace

namespace detail {
bool looks_closed(const Track& track, const BoundaryLists& b) {
  return boundary_closes(track.of(ConeColor::blue), b.left) && boundary_closes(track.of(ConeColor::yellow), b.right);
}
}  // namespace detail

Expected<TrackFile> parse_track_file(std::string_view content, std::string_view source,
                                     std::optional<std::string_view> epfl_centerline,
                                     std::string_view centerline_source, const GeometryLimits& limits) {
  std::string why;
  if (!limits.valid(&why)) return Status(StatusCode::invalid_argument, "GeometryLimits: " + why);
  content = detail::strip_bom(content);
  if (epfl_centerline) epfl_centerline = detail::strip_bom(*epfl_centerline);
  if (detail::trim(content).empty()) return Status(StatusCode::parse_error, located(source, 0, "empty file"));
  const auto format = detect_track_format(content);
  if (!format) {
    const auto lines = detail::nonblank_lines(content);
    std::size_t k = 0;
    while (k + 1 < lines.size() && detail::is_comment(lines[k].text)) ++k;
    return Status(StatusCode::parse_error, located(source, lines[k].number, describe_unknown_format(content)));
  }
  try {
    detail::ReadTrack r = read_format(*format, content, epfl_centerline, limits);
    if (r.track.cone_count() == 0)
      return Status(StatusCode::parse_error, located(source, 0, "track has no cones"));
    if (r.track.name.empty() && !r.has_name)
      r.track.name = std::filesystem::path(std::string(source)).stem().string();
    TrackFile file;
    complete(r, *format, epfl_centerline.has_value(), limits, source, file.warnings);
    file.track = std::move(r.track);
    return file;
  } catch (const detail::CompanionParseError& e) {
    return Status(StatusCode::parse_error, located(centerline_source, e.line, e.what()));
  } catch (const detail::ParseError& e) {
    return Status(StatusCode::parse_error, located(source, e.line, e.what()));
  }
}

Expected<TrackFile> read_track_file(const std::filesystem::path& path, const GeometryLimits& limits) {
  const auto content = read_file(path);
  if (!content) return Status(StatusCode::not_found, path.string() + ": cannot open file");
  const std::string name = path.filename().string();
  const std::string suffix = "_cones.csv";
  if (name.size() > suffix.size() && name.ends_with(suffix)) {
    const auto cl = path.parent_path() / (name.substr(0, name.size() - suffix.size()) + "_center_line.csv");
    if (std::filesystem::exists(cl)) {
      const auto centerline = read_file(cl);
      if (!centerline) return Status(StatusCode::not_found, cl.string() + ": cannot open file");
      return parse_track_file(*content, path.string(), *centerline, cl.string(), limits);
    }
  }
  return parse_track_file(*content, path.string(), std::nullopt, "centerline", limits);
}

Expected<Track> read_track(const std::filesystem::path& path) {
  auto f = read_track_file(path);
  if (!f) return f.error();
  return std::move(f->track);
}

Expected<Track> parse_track(std::string_view content, std::string_view source,
                            std::optional<std::string_view> epfl_centerline, std::string_view centerline_source) {
  auto f = parse_track_file(content, source, epfl_centerline, centerline_source);
  if (!f) return f.error();
  return std::move(f->track);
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
  return Status(StatusCode::not_found, "no built-in track '" + std::string(name) + "' (available: " + avail + ")");
}

}  // namespace fsd::io
