// SPDX-License-Identifier: MIT
#include "lap_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "fsd/plot/canvas.hpp"
#include "time_plot.hpp"

namespace fsd::app {
namespace colors = plot::colors;

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
/// The most laps drawn: lap 1 and the last ones (a legend entry each).
constexpr std::size_t kMaxLaps = 10;

/// One trace: distance from the timing line [m] and a value.
struct Trace {
  std::vector<double> d_m, v;
};

/// Distinct colours (BGR) for the laps, cycled.
cv::Scalar lap_colour(std::size_t k) {
  static const cv::Scalar palette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                                       {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {34, 189, 188},
                                       {207, 190, 23},  {127, 127, 127}};
  return palette[k % std::size(palette)];
}

/// The laps drawn: all when there are at most kMaxLaps, else lap 1 and the last kMaxLaps - 1.
std::vector<int> laps_drawn(std::size_t laps) {
  std::vector<int> out;
  for (std::size_t k = 1; k <= laps; ++k)
    if (laps <= kMaxLaps || k == 1 || k + kMaxLaps - 1 > laps) out.push_back(static_cast<int>(k));
  return out;
}

/// Lap `lap`'s rows from its timing-line crossing to the next one: the lap's rows from the
/// first one past the line (lap 1 starts before it) until the distance wraps.
template <class F>
Trace lap_trace(const sim::RunResult& r, int lap, double s_line, double length, F value) {
  Trace t;
  bool started = false;
  for (const auto& row : r.log) {
    if (row.lap != lap) continue;
    const double d = std::fmod(std::fmod(row.s_m - s_line, length) + length, length);
    if (!started && d > 0.5 * length) continue;
    started = true;
    if (!t.d_m.empty() && d < t.d_m.back() - 0.5 * length) break;
    t.d_m.push_back(d);
    t.v.push_back(value(row));
  }
  return t;
}

/// The minimum-time line's profile at the centerline distance of each of its points.
template <class F>
Trace reference_trace(const sim::Scenario& sc, const planning::RaceLine& line, double s_line, F value) {
  const double length = sc.path->length_m();
  std::vector<std::pair<double, double>> pv;
  double hint = -1.0;
  for (std::size_t i = 0; i < line.points.size(); ++i) {
    hint = sc.path->project(line.points[i], hint).s_m;
    pv.emplace_back(std::fmod(std::fmod(hint - s_line, length) + length, length), value(line.profile, i));
  }
  std::sort(pv.begin(), pv.end());
  Trace t;
  for (const auto& [d, v] : pv) t.d_m.push_back(d), t.v.push_back(v);
  return t;
}

struct Range {
  double lo = 0.0, hi = 1.0;
  void cover(const std::vector<double>& v) {
    for (double x : v)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  }
};

/// One plot of the laps' `value` (and the reference's, when given) against distance.
template <class F, class G>
cv::Mat distance_plot(const sim::Scenario& sc, const sim::RunResult& r, const planning::RaceLine* ref, int width,
                      const std::string& title, const std::string& y_label, F value, G ref_value, bool symmetric) {
  const double length = sc.path->length_m(), s_line = sc.timing.front().s_m;
  std::vector<std::pair<Trace, std::string>> laps;
  for (int k : laps_drawn(r.laps.size())) laps.emplace_back(lap_trace(r, k, s_line, length, value), "lap " + std::to_string(k));
  Trace reference;
  if (ref) reference = reference_trace(sc, *ref, s_line, ref_value);
  Range y;
  for (const auto& [t, name] : laps) y.cover(t.v);
  y.cover(reference.v);
  if (symmetric) y.hi = std::max(y.hi, -y.lo), y.lo = -y.hi;
  const double pad = 0.05 * (y.hi - y.lo);
  TimePlot plot(width, 360, 0.0, length, symmetric ? y.lo - pad : 0.0, y.hi + pad, title,
                "distance along the centerline from the timing line [m]", y_label);
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (std::size_t i = 0; i < laps.size(); ++i) {
    plot.series(laps[i].first.d_m, laps[i].first.v, lap_colour(i), 1);
    legend.emplace_back(laps[i].second, lap_colour(i));
  }
  if (ref) {
    plot.series(reference.d_m, reference.v, colors::dark, 2);
    legend.emplace_back("min-time line (QSS)", colors::dark);
  }
  plot.legend(legend);
  return plot.finish().clone();
}

}  // namespace

cv::Mat lap_plots(const sim::Scenario& sc, const sim::RunResult& r, const RaceReference& ref, int width) {
  if (!sc.path->closed() || r.laps.empty() || sc.timing.empty() || sc.discipline == sim::Discipline::skidpad)
    return {};
  const planning::RaceLine* line = ref.lines ? &ref.lines->min_time : nullptr;
  const cv::Mat speed = distance_plot(
      sc, r, line, width, "speed per lap and the minimum-time line's QSS speed", "speed [m/s]",
      [](const sim::LogRow& l) { return std::hypot(l.vx_mps, l.vy_mps); },
      [](const planning::LineProfile& p, std::size_t i) { return p.speed_mps[i]; }, false);
  const cv::Mat steer = distance_plot(
      sc, r, nullptr, width, "steering angle per lap (road wheels, left positive)", "steering angle [deg]",
      [](const sim::LogRow& l) { return l.steer_rad * kRadToDeg; },
      [](const planning::LineProfile&, std::size_t) { return 0.0; }, true);
  const cv::Mat lateral = distance_plot(
      sc, r, line, width, "lateral acceleration per lap and the minimum-time line's (left positive)",
      "lateral acceleration [m/s^2]", [](const sim::LogRow& l) { return l.ay_mps2; },
      [](const planning::LineProfile& p, std::size_t i) { return p.lateral_mps2[i]; }, true);
  std::vector<cv::Mat> plots{speed, steer, lateral};
  // With simulated sensors: the detector's latest frame at each log row — how many cones
  // it holds (where perception sees few), and of them the false and the wrong-colour ones
  // (drawn when there are any).
  const auto count_plot = [&](const char* title, int sim::LogRow::*count) {
    const bool any = std::any_of(r.log.begin(), r.log.end(), [&](const sim::LogRow& l) { return l.*count > 0; });
    if (!any) return;
    plots.push_back(distance_plot(
        sc, r, nullptr, width, title, "cones [count]", [&](const sim::LogRow& l) { return static_cast<double>(l.*count); },
        [](const planning::LineProfile&, std::size_t) { return 0.0; }, false));
  };
  count_plot("cones per detector frame (the latest frame at each log row)", &sim::LogRow::cones_seen);
  count_plot("false cones per detector frame (not a real cone)", &sim::LogRow::false_cones_seen);
  count_plot("wrong-colour cones per detector frame (a real cone reported as another colour)",
             &sim::LogRow::wrong_colour_seen);
  cv::Mat out;
  cv::vconcat(plots, out);
  return out;
}

}  // namespace fsd::app
