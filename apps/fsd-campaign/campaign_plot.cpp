// SPDX-License-Identifier: MIT
#include "campaign_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/imgproc.hpp>
#include <string>

#include "fsd/plot/canvas.hpp"

namespace fsd::app {
using plot::Canvas;
namespace colors = plot::colors;
namespace {

using campaign::CaseOutcome;
using campaign::ReportRow;

constexpr int kWidth = 1400;      // drawing area [px]
constexpr int kLabelW = 190;      // row labels of the grid [px]
constexpr int kChartH = 330;      // the two charts below the grid [px]
constexpr double kFont = 0.45;

/// Pixel coordinates with y down inside the canvas' drawing area.
class Sheet {
 public:
  Sheet(int height, const std::string& title)
      : h_(height), canvas_(BoundingBox{{0.0, 0.0}, {double(kWidth), double(height)}}, kWidth + 100, 50, 50) {
    canvas_.title(title);
  }
  cv::Point at(double x, double y) const { return canvas_.px({x, h_ - y}); }
  void rect(double x0, double y0, double x1, double y1, const cv::Scalar& c, bool filled = true) {
    cv::rectangle(canvas_.image(), at(x0, y0), at(x1, y1), c, filled ? cv::FILLED : 1, cv::LINE_8);
  }
  void line(double x0, double y0, double x1, double y1, const cv::Scalar& c, int t = 1) {
    cv::line(canvas_.image(), at(x0, y0), at(x1, y1), c, t, cv::LINE_AA);
  }
  /// Text with its left end (align 0), centre (0.5) or right end (1) at x, baseline at y.
  void text(const std::string& s, double x, double y, double align = 0.0, double scale = kFont,
            const cv::Scalar& c = colors::dark, int thickness = 1) {
    int base = 0;
    const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &base);
    canvas_.text(s, at(x - align * size.width, y), scale, c, thickness);
  }
  static int text_width(const std::string& s, double scale = kFont) {
    int base = 0;
    return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base).width;
  }
  Canvas& canvas() { return canvas_; }

 private:
  int h_;
  Canvas canvas_;
};

std::string seed_label(const campaign::CaseParams& p) {
  return p.seed_offset ? "+" + std::to_string(*p.seed_offset) : std::to_string(p.seed);
}

template <typename T>
std::size_t index_of(std::vector<T>& v, const T& x) {
  auto it = std::find(v.begin(), v.end(), x);
  if (it != v.end()) return static_cast<std::size_t>(it - v.begin());
  v.push_back(x);
  return v.size() - 1;
}

struct Cell {
  int cases = 0, passed = 0, errors = 0, not_run = 0;
};

cv::Scalar cell_colour(const Cell& c) {
  if (c.cases == 0) return colors::white;
  if (c.not_run == c.cases) return colors::light;
  if (c.errors > 0) return colors::purple;
  if (c.passed == c.cases) return colors::green;
  if (c.passed == 0) return colors::red;
  return colors::orange;
}

struct Grid {
  std::vector<std::string> layouts, seeds;
  std::map<std::pair<std::size_t, std::size_t>, Cell> cells;
  double cell_w = 0, cell_h = 0;
  double height() const { return 40 + cell_h * static_cast<double>(layouts.size()) + 60; }
};

Grid make_grid(const std::vector<ReportRow>& rows) {
  Grid g;
  for (const auto& r : rows) {
    const std::size_t i = index_of(g.layouts, r.params.layout), j = index_of(g.seeds, seed_label(r.params));
    Cell& c = g.cells[{i, j}];
    ++c.cases;
    c.passed += r.verdict.passed ? 1 : 0;
    c.errors += r.result.outcome.run == CaseOutcome::Run::error ? 1 : 0;
    c.not_run += r.result.outcome.run == CaseOutcome::Run::not_run ? 1 : 0;
  }
  g.cell_w = std::clamp((kWidth - kLabelW - 20.0) / std::max<std::size_t>(1, g.seeds.size()), 4.0, 70.0);
  g.cell_h = std::clamp(760.0 / std::max<std::size_t>(1, g.layouts.size()), 6.0, 26.0);
  return g;
}

void draw_grid(Sheet& s, const Grid& g, double top) {
  s.text("pass / fail per layout and sensor seed (cell: cases passed / cases when more than one)", 0, top + 14, 0, 0.55);
  const double y0 = top + 40, x0 = kLabelW;
  // Column labels: as many as fit without touching.
  int widest = 0;
  for (const auto& l : g.seeds) widest = std::max(widest, Sheet::text_width(l, 0.4));
  const std::size_t every = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil((widest + 6) / g.cell_w)));
  for (std::size_t j = 0; j < g.seeds.size(); j += every) s.text(g.seeds[j], x0 + (j + 0.5) * g.cell_w, y0 - 6, 0.5, 0.4);
  const std::size_t row_every = g.cell_h >= 12 ? 1 : static_cast<std::size_t>(std::ceil(12.0 / g.cell_h));
  for (std::size_t i = 0; i < g.layouts.size(); ++i) {
    const double y = y0 + i * g.cell_h;
    if (i % row_every == 0) s.text(g.layouts[i], x0 - 8, y + g.cell_h / 2 + 5, 1.0, std::min(kFont, g.cell_h / 30.0 + 0.1));
    for (std::size_t j = 0; j < g.seeds.size(); ++j) {
      auto it = g.cells.find({i, j});
      if (it == g.cells.end()) continue;
      const Cell& c = it->second;
      const double x = x0 + j * g.cell_w;
      s.rect(x + 1, y + 1, x + g.cell_w - 1, y + g.cell_h - 1, cell_colour(c));
      const std::string n = std::to_string(c.passed) + "/" + std::to_string(c.cases);
      if (c.cases > 1 && Sheet::text_width(n, 0.38) + 4 < g.cell_w && g.cell_h >= 14)
        s.text(n, x + g.cell_w / 2, y + g.cell_h / 2 + 4, 0.5, 0.38, colors::white);
    }
  }
  const double ly = y0 + g.layouts.size() * g.cell_h + 28;
  double lx = x0;
  for (const auto& [label, c] : std::vector<std::pair<std::string, cv::Scalar>>{
           {"all passed", colors::green}, {"some passed", colors::orange}, {"none passed", colors::red},
           {"fsd-sim error", colors::purple}, {"not run", colors::light}}) {
    s.rect(lx, ly - 12, lx + 16, ly + 2, c);
    s.text(label, lx + 22, ly, 0, kFont);
    lx += 40 + Sheet::text_width(label);
  }
}

/// Round tick step (1, 2, 5 x 10^k) for about n ticks over span.
double tick_step(double span, int n) {
  const double raw = span / std::max(1, n), p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

std::string fixed(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void draw_ratios(Sheet& s, const campaign::Manifest& m, const std::vector<ReportRow>& rows, double x0, double top, double w) {
  std::vector<double> lap1, racing;
  for (const auto& r : rows) {
    const auto& o = r.result.outcome;
    if (o.run != CaseOutcome::Run::ran || o.lap_ratios.empty()) continue;
    lap1.push_back(o.lap_ratios[0]);
    if (o.lap_ratios.size() > 1) racing.push_back(campaign::max_racing_ratio(o));
  }
  s.text("lap time / QSS bound: lap 1 and the slowest of laps 2-n, per case", x0, top + 14, 0, 0.55);
  if (lap1.empty()) {
    s.text("no lap completed", x0 + w / 2, top + kChartH / 2, 0.5, 0.6);
    return;
  }
  double lo = *std::min_element(lap1.begin(), lap1.end()), hi = *std::max_element(lap1.begin(), lap1.end());
  for (double r : racing) lo = std::min(lo, r), hi = std::max(hi, r);
  for (const auto& lim : {m.criteria.max_lap1_ratio, m.criteria.max_lap_ratio})
    if (lim) lo = std::min(lo, *lim), hi = std::max(hi, *lim);
  const double bin = std::max(0.005, tick_step(hi - lo, 40));
  lo = std::floor(lo / bin) * bin - bin;
  hi = std::ceil(hi / bin) * bin + bin;
  const int nbins = static_cast<int>(std::lround((hi - lo) / bin));
  std::vector<int> c1(nbins, 0), c2(nbins, 0);
  for (double r : lap1) ++c1[std::clamp(static_cast<int>((r - lo) / bin), 0, nbins - 1)];
  for (double r : racing) ++c2[std::clamp(static_cast<int>((r - lo) / bin), 0, nbins - 1)];
  const int cmax = std::max(*std::max_element(c1.begin(), c1.end()), *std::max_element(c2.begin(), c2.end()));
  const double px0 = x0 + 50, px1 = x0 + w - 10, py0 = top + 40, py1 = top + kChartH - 50;
  auto X = [&](double v) { return px0 + (v - lo) / (hi - lo) * (px1 - px0); };
  auto Y = [&](double n) { return py1 - n / std::max(1, cmax) * (py1 - py0); };
  const double ystep = std::max(1.0, tick_step(cmax, 5));
  for (double n = 0; n <= cmax; n += ystep) {
    s.line(px0, Y(n), px1, Y(n), colors::light);
    s.text(fixed(n, 0), px0 - 6, Y(n) + 5, 1.0);
  }
  const double bw = (px1 - px0) / nbins;
  for (int b = 0; b < nbins; ++b) {
    if (c1[b]) s.rect(X(lo + b * bin) + 1, Y(c1[b]), X(lo + b * bin) + bw / 2, py1, colors::blue);
    if (c2[b]) s.rect(X(lo + b * bin) + bw / 2, Y(c2[b]), X(lo + (b + 1) * bin) - 1, py1, colors::orange);
  }
  const double xstep = tick_step(hi - lo, 8);
  const int dec = xstep >= 0.1 ? 1 : xstep >= 0.01 ? 2 : 3;
  for (double v = std::ceil(lo / xstep) * xstep; v <= hi + 1e-9; v += xstep) {
    s.line(X(v), py1, X(v), py1 + 5, colors::dark);
    s.text(fixed(v, dec), X(v), py1 + 20, 0.5);
  }
  s.line(px0, py1, px1, py1, colors::dark);
  s.line(px0, py0, px0, py1, colors::dark);
  for (const auto& [lim, label] : {std::pair{m.criteria.max_lap1_ratio, "lap 1 limit"}, std::pair{m.criteria.max_lap_ratio, "laps 2-n limit"}})
    if (lim) {
      s.line(X(*lim), py0, X(*lim), py1, colors::red, 2);
      s.text(label, X(*lim) + 4, py0 + 12, 0, 0.4, colors::red);
    }
  s.text("cases", x0, py0 - 10, 0, 0.4);
  s.rect(px0, py1 + 32, px0 + 14, py1 + 44, colors::blue);
  s.text("lap 1 (" + std::to_string(lap1.size()) + ")", px0 + 20, py1 + 44);
  s.rect(px0 + 160, py1 + 32, px0 + 174, py1 + 44, colors::orange);
  s.text("laps 2-n, slowest (" + std::to_string(racing.size()) + ")", px0 + 180, py1 + 44);
}

void draw_reasons(Sheet& s, const campaign::Aggregate& a, double x0, double top, double w) {
  s.text("failure reasons (cases)", x0, top + 14, 0, 0.55);
  if (a.reasons.empty()) {
    s.text(a.cases ? "every case passed" : "no cases", x0 + w / 2, top + kChartH / 2, 0.5, 0.6, colors::green, 2);
    return;
  }
  const std::size_t shown = std::min<std::size_t>(a.reasons.size(), 11);
  int label_w = 0;
  for (std::size_t i = 0; i < shown; ++i) label_w = std::min(260, std::max(label_w, Sheet::text_width(a.reasons[i].reason)));
  const double bx = x0 + label_w + 12, bmax = x0 + w - 50, row = std::min(26.0, (kChartH - 60.0) / shown);
  const int top_count = a.reasons.front().cases;
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& r = a.reasons[i];
    const double y = top + 40 + i * row;
    std::string label = r.reason;
    while (label.size() > 4 && Sheet::text_width(label) > label_w) label = label.substr(0, label.size() - 4) + "...";
    s.text(label, bx - 8, y + row / 2 + 5, 1.0);
    const double len = (bmax - bx) * r.cases / std::max(1, top_count);
    s.rect(bx, y + 3, bx + std::max(2.0, len), y + row - 3, colors::red);
    s.text(std::to_string(r.cases), bx + len + 6, y + row / 2 + 5);
  }
  if (shown < a.reasons.size()) s.text("+ " + std::to_string(a.reasons.size() - shown) + " more in results.md", bx, top + kChartH - 12);
}

}  // namespace

bool write_campaign_png(const campaign::Manifest& m, const std::vector<ReportRow>& rows, const campaign::Aggregate& a,
                        const std::filesystem::path& png) {
  const Grid g = make_grid(rows);
  const double height = g.height() + kChartH;
  char title[256];
  std::snprintf(title, sizeof title, "campaign %s: %d of %d cases passed (%.1f %%)", m.name.c_str(), a.passed, a.cases,
                a.cases ? 100.0 * a.passed / a.cases : 0.0);
  Sheet s(static_cast<int>(std::ceil(height)), title);
  draw_grid(s, g, 0);
  draw_ratios(s, m, rows, 0, g.height(), kWidth * 0.55);
  draw_reasons(s, a, kWidth * 0.6, g.height(), kWidth * 0.4);
  return s.canvas().save(png);
}

}  // namespace fsd::app
