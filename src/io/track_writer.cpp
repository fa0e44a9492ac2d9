// SPDX-License-Identifier: MIT
// The fsd_csv writer. It writes only what its reader reads back to the same
// values: anything the reader would refuse is refused here, with the reason.
#include <charconv>
#include <cmath>
#include <fstream>
#include <string>

#include "fsd/io/track_io.hpp"
#include "parse_error.hpp"
#include "readers.hpp"

namespace fsd::io {
namespace {

/// Shortest decimal text that reads back to exactly the same double.
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Status refuse(const std::string& why) {
  return Status(StatusCode::invalid_argument, "cannot write the track: " + why + " (fsd_csv would not read it back)");
}

Status check_name(const std::string& name) {
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f) return refuse("its name contains a control character or line break");
  if (!name.empty() && (name.front() == ' ' || name.back() == ' '))
    return refuse("its name starts or ends with a space");
  return {};
}

Status check_cone(const Coned& c, std::size_t i) {
  const std::string what = std::string(to_string(c.color)) + " cone " + std::to_string(i);
  const auto& m = c.covariance;
  if (!m.allFinite()) return refuse(what + ": the covariance is not finite");
  if (m(0, 1) != m(1, 0)) return refuse(what + ": the covariance is not symmetric");
  try {
    detail::check_covariance(m(0, 0), m(0, 1), m(1, 1), 0);
  } catch (const detail::ParseError& e) {
    return refuse(what + ": " + e.what());
  }
  for (float mass : c.belief.mass)
    if (!(std::isfinite(mass) && mass >= 0.0f)) return refuse(what + ": a colour belief mass is negative or not finite");
  return {};
}

/// Everything fsd_csv's reader checks, on the whole track.
Status check_writable(const Track& t, const GeometryLimits& limits) {
  if (Status s = check_name(t.name); !s.ok()) return s;
  if (Status s = check_track_coordinates(t, limits); !s.ok()) return refuse(s.message());
  for (const auto& list : t.cones)
    for (std::size_t i = 0; i < list.size(); ++i)
      if (Status s = check_cone(list[i], i); !s.ok()) return s;
  if (t.centerline && t.centerline->empty()) return refuse("its centerline is empty (it would read back as none)");
  if (t.centerline)
    for (std::size_t i = 0; i < t.centerline->size(); ++i) {
      const auto& p = (*t.centerline)[i];
      if (std::isinf(p.width_left_m) || std::isinf(p.width_right_m))
        return refuse("centerline point " + std::to_string(i) + ": a width is infinite (finite or nan only)");
    }
  return {};
}

void append_cone(std::string& out, const Coned& c) {
  out += "cone," + std::string(to_string(c.color)) + "," + num(c.position.x()) + "," + num(c.position.y()) + "," +
         num(c.covariance(0, 0)) + "," + num(c.covariance(0, 1)) + "," + num(c.covariance(1, 1));
  if (c.belief.total() > 0.0f)
    for (float m : c.belief.mass) out.append(",").append(num(m));
  out += "\n";
}

}  // namespace

Expected<std::string> format_track(const Track& t, const GeometryLimits& limits) {
  if (Status s = check_writable(t, limits); !s.ok()) return s;
  std::string out;
  out += std::string(detail::kFsdCsvMagic) + "\n";
  out += "# fsd canonical track format, see docs/track-format.md\n";
  out += "name," + t.name + "\n";
  out += std::string("closed,") + (t.closed ? "1" : "0") + "\n";
  out += "start," + num(t.start.x) + "," + num(t.start.y) + "," + num(t.start.yaw) + "\n";
  for (ConeColor color : kAllConeColors)
    for (const Coned& c : t.of(color)) append_cone(out, c);
  for (const auto& p : t.virtual_boundary) out += "virtual," + num(p.x()) + "," + num(p.y()) + "\n";
  for (const auto& l : t.timekeeping)
    out += "timekeeping," + num(l.a.x()) + "," + num(l.a.y()) + "," + num(l.b.x()) + "," + num(l.b.y()) + "\n";
  if (t.centerline)
    for (const auto& p : *t.centerline)
      out += "centerline," + num(p.x) + "," + num(p.y) + "," + num(p.width_left_m) + "," + num(p.width_right_m) + "\n";
  return out;
}

Status write_track(const Track& track, const std::filesystem::path& path, const GeometryLimits& limits) {
  const auto text = format_track(track, limits);
  if (!text) return text.error();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status(StatusCode::not_found, path.string() + ": cannot open for writing");
  out << *text;
  out.close();
  if (!out) return Status(StatusCode::internal, path.string() + ": write failed");
  return {};
}

}  // namespace fsd::io
