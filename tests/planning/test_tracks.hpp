// SPDX-License-Identifier: MIT
#pragma once
// Test-only track helpers (the library does no I/O): the EPFL track_database CSVs, a
// local-view emulator and lane checks against a ground-truth centerline.
#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <fstream>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "source_dir.hpp"
#include "fsd/core/track.hpp"
#include "fsd/planning/gate_tree.hpp"

namespace fsd::planning::testing {

inline std::string data_dir() {
  const char* d = std::getenv("FSD_DATA_DIR");
  return d ? std::string(d) : std::string(fsd::testing::source_dir()) + "/data";
}

inline std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

/// EPFL `<name>_cones.csv` (cone_type,X,Y,...) + `<name>_center_line.csv` (x,y,right_width,
/// left_width). Start pose left at identity, like the io reader does for this format.
inline Track read_epfl(const std::string& stem) {
  Track t;
  t.name = stem;
  t.closed = true;
  for (const auto& r : read_csv(stem + "_cones.csv")) {
    Coned c;
    c.position = {std::stod(r.at(1)), std::stod(r.at(2))};
    const std::string& type = r.at(0);
    c.color = type == "blue"         ? ConeColor::blue
              : type == "yellow"     ? ConeColor::yellow
              : type == "big_orange" ? ConeColor::orange_big
              : type == "orange"     ? ConeColor::orange_small
                                     : ConeColor::unknown;
    t.add(c);
  }
  std::vector<CenterlinePoint> cl;
  for (const auto& r : read_csv(stem + "_center_line.csv"))
    cl.push_back({std::stod(r.at(0)), std::stod(r.at(1)), std::stod(r.at(3)), std::stod(r.at(2))});
  t.centerline = cl;
  return t;
}

/// Distance from p to a polyline (closed or open).
inline double distance_to_polyline(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& pl,
                                   bool closed, std::size_t* seg = nullptr) {
  double best = 1e300;
  const std::size_t n = closed ? pl.size() : pl.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = pl[i], b = pl[(i + 1) % pl.size()];
    const Eigen::Vector2d ab = b - a;
    const double u = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    const double d = (a + u * ab - p).norm();
    if (d < best) {
      best = d;
      if (seg) *seg = i;
    }
  }
  return best;
}

inline bool segments_intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                               const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0;
}

/// Number of path segments crossing a boundary polyline (blue or yellow cones in order).
inline int boundary_crossings(const std::vector<Eigen::Vector2d>& path, bool path_closed,
                              const Track& t) {
  int n = 0;
  for (ConeColor side : {ConeColor::blue, ConeColor::yellow}) {
    const auto b = t.positions(side);
    const std::size_t nb = t.closed ? b.size() : b.size() - 1;
    const std::size_t np = path_closed ? path.size() : path.size() - 1;
    for (std::size_t i = 0; i < np; ++i)
      for (std::size_t j = 0; j < nb; ++j)
        n += segments_intersect(path[i], path[(i + 1) % path.size()], b[j], b[(j + 1) % b.size()]);
  }
  return n;
}

inline std::vector<Eigen::Vector2d> centerline_points(const Track& t) {
  std::vector<Eigen::Vector2d> v;
  for (const auto& p : *t.centerline) v.push_back({p.x, p.y});
  return v;
}

/// Points every `step_m` along a polyline.
inline std::vector<Eigen::Vector2d> densify(const std::vector<Eigen::Vector2d>& pl, bool closed,
                                            double step_m) {
  std::vector<Eigen::Vector2d> out;
  const std::size_t n = closed ? pl.size() : pl.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = pl[i], b = pl[(i + 1) % pl.size()];
    const int k = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step_m)));
    for (int j = 0; j < k; ++j) out.push_back(a + (b - a) * (static_cast<double>(j) / k));
  }
  if (!closed) out.push_back(pl.back());
  return out;
}


/// PacSim YAML (left/right lists of `- position: [x, y, z]` + `class:`), parsed line by
/// line — just enough for the files in data/tracks/pacsim.
inline Track read_pacsim(const std::string& path) {
  Track t;
  t.name = path;
  std::ifstream in(path);
  std::string line;
  bool in_lists = false;
  Eigen::Vector2d pos = Eigen::Vector2d::Zero();
  bool have_pos = false;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    const std::string l = line.substr(first);
    if (l.rfind("lanesFirstWithLastConnected:", 0) == 0) t.closed = l.find("true") != std::string::npos;
    if (l == "left:" || l == "right:" || l == "time_keeping:" || l.rfind("unknown:", 0) == 0) in_lists = true;
    if (l.rfind("start:", 0) == 0) in_lists = false;
    if (l.rfind("- position: [", 0) == 0 && in_lists) {
      std::stringstream ss(l.substr(13));
      char comma;
      ss >> pos.x() >> comma >> pos.y();
      have_pos = true;
    } else if (l.rfind("position: [", 0) == 0 && !in_lists && t.start.x == 0 && t.start.y == 0) {
      std::stringstream ss(l.substr(11));
      char comma;
      ss >> t.start.x >> comma >> t.start.y;
    } else if (l.rfind("class: ", 0) == 0 && have_pos) {
      const std::string c = l.substr(7);
      Coned k;
      k.position = pos;
      k.color = c == "blue" ? ConeColor::blue : c == "yellow" ? ConeColor::yellow
                : c == "small-orange" ? ConeColor::orange_small : c == "big-orange" ? ConeColor::orange_big
                : ConeColor::unknown;
      if (c == "blue" || c == "yellow" || c == "small-orange" || c == "big-orange") t.add(k);
      have_pos = false;
    }
  }
  return t;
}

/// EUFS CSV: tag,x,y,direction,... with a car_start row.
inline Track read_eufs(const std::string& path) {
  Track t;
  t.name = path;
  t.closed = true;
  for (const auto& r : read_csv(path)) {
    const std::string& tag = r.at(0);
    const double x = std::stod(r.at(1)), y = std::stod(r.at(2));
    if (tag == "car_start") {
      t.start = {x, y, std::stod(r.at(3))};
      continue;
    }
    Coned k;
    k.position = {x, y};
    k.color = tag == "blue" ? ConeColor::blue : tag == "yellow" ? ConeColor::yellow
              : tag == "big_orange" ? ConeColor::orange_big : tag == "orange" ? ConeColor::orange_small
              : ConeColor::unknown;
    t.add(k);
  }
  return t;
}

/// Even-odd point-in-polygon.
inline bool inside_polygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

/// The lane of a closed track: a point is in it when exactly one boundary polygon
/// encloses it.
struct Lane {
  std::vector<Eigen::Vector2d> left, right;
  explicit Lane(const Track& t) : left(t.positions(ConeColor::blue)), right(t.positions(ConeColor::yellow)) {}
  bool contains(const Eigen::Vector2d& p) const { return inside_polygon(p, left) != inside_polygon(p, right); }
};
inline bool in_lane(const Eigen::Vector2d& p, const Track& t) { return Lane(t).contains(p); }

/// `o` with tight rows off (and so the colour-blind fallback): the counterfactual of the
/// tests that show what tight rows do.
inline GateTreeOptions without_tight_rows(GateTreeOptions o = {}) {
  o.one_boundary.tight_row_spacing_m = 0.0;
  return o;
}

/// Reverses `center` when it runs against the driving direction (blue must be on the left).
inline void orient_centerline(std::vector<Eigen::Vector2d>* center, const Track& t) {
  const auto& c = *center;
  int left = 0, right = 0;
  for (std::size_t i = 0; i + 1 < c.size(); i += 5) {
    const Eigen::Vector2d d = c[i + 1] - c[i];
    double best = 1e300;
    Eigen::Vector2d nb = c[i];
    for (const auto& k : t.of(ConeColor::blue))
      if ((k.position - c[i]).squaredNorm() < best) {
        best = (k.position - c[i]).squaredNorm();
        nb = k.position;
      }
    const Eigen::Vector2d r = nb - c[i];
    (d.x() * r.y() - d.y() * r.x() > 0 ? left : right)++;
  }
  if (right > left) std::reverse(center->begin(), center->end());
}

/// Stand-in true centerline for tracks without one: for each blue cone the midpoint to
/// the nearest point of the yellow boundary, in blue order.
inline std::vector<Eigen::Vector2d> midline(const Track& t) {
  const auto left = t.positions(ConeColor::blue);
  const auto right = t.positions(ConeColor::yellow);
  std::vector<Eigen::Vector2d> out;
  for (const auto& l : left) {
    std::size_t seg = 0;
    distance_to_polyline(l, right, t.closed, &seg);
    const Eigen::Vector2d a = right[seg], b = right[(seg + 1) % right.size()];
    const double u = std::clamp((l - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-12), 0.0, 1.0);
    out.push_back(0.5 * (l + a + u * (b - a)));
  }
  return out;
}

/// A path planned in the vehicle frame of `pose`, in the global frame.
inline std::vector<Eigen::Vector2d> global_path(std::span<const PathPoint> path, const Pose2d& pose) {
  std::vector<Eigen::Vector2d> global;
  for (const PathPoint& p : path) global.push_back(pose.transform(p.position));
  return global;
}

// The first `len` metres of a global-frame path (all of it when shorter: the view may
// end earlier in tight corners) stay in the lane, checked every 0.25 m. *length gets the
// path length.
inline bool first_metres_in_lane(const std::vector<Eigen::Vector2d>& path, const Lane& lane, double len,
                          double* length) {
  double s = 0;
  for (std::size_t i = 1; i < path.size(); ++i) s += (path[i] - path[i - 1]).norm();
  *length = s;
  s = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d a = path[i - 1], b = path[i];
    const double seg = (b - a).norm();
    for (double u = 0; u < seg; u += 0.25) {
      if (s + u > len) return true;
      if (!lane.contains(a + (b - a) * (u / seg))) return false;
    }
    s += seg;
  }
  return lane.contains(path.back());
}

}  // namespace fsd::planning::testing
