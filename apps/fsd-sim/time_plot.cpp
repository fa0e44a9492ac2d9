// SPDX-License-Identifier: MIT
#include "time_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "fsd/plot/canvas.hpp"

namespace fsd::app {
namespace colors = plot::colors;

TimePlot::TimePlot(int width, int height, double x0, double x1, double y0, double y1, std::string title,
                   std::string x_label, std::string y_label)
    : w_(width), h_(height), x0_(x0), x1_(x1 > x0 ? x1 : x0 + 1.0), y0_(y0), y1_(y1 > y0 ? y1 : y0 + 1.0),
      title_(std::move(title)), xl_(std::move(x_label)), yl_(std::move(y_label)),
      img_(height, width, CV_8UC3, colors::white) {}

cv::Point TimePlot::px(double x, double y) const {
  const double u = left_ + (x - x0_) / (x1_ - x0_) * (w_ - left_ - right_);
  const double v = h_ - bottom_ - (y - y0_) / (y1_ - y0_) * (h_ - top_ - bottom_);
  // Clamp so that out-of-range samples stay on the frame instead of overflowing int.
  return {static_cast<int>(std::lround(std::clamp(u, -1e4, 1e4))), static_cast<int>(std::lround(std::clamp(v, -1e4, 1e4)))};
}

double TimePlot::nice_step(double span, int n) {
  if (!(span > 0.0) || n < 1) return 1.0;
  const double raw = span / n, base = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * base >= raw) return m * base;
  return 10.0 * base;
}

void TimePlot::shade(double xa, double xb, const cv::Scalar& c) {
  const cv::Point a = px(std::max(xa, x0_), y1_), b = px(std::min(xb, x1_), y0_);
  if (b.x > a.x) cv::rectangle(img_, a, b, c, cv::FILLED);
}

void TimePlot::vline(double x, const cv::Scalar& c, const std::string& label) {
  if (x < x0_ || x > x1_) return;
  cv::line(img_, px(x, y0_), px(x, y1_), c, 1, cv::LINE_AA);
  if (!label.empty()) cv::putText(img_, label, px(x, y1_) + cv::Point(3, 14), cv::FONT_HERSHEY_SIMPLEX, 0.4, c, 1, cv::LINE_AA);
}

void TimePlot::series(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& c, int t) {
  std::vector<cv::Point> p;
  p.reserve(x.size());
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) p.push_back(px(x[i], std::min(y[i], y1_)));
  if (p.size() >= 2) cv::polylines(img_, p, false, c, t, cv::LINE_AA);
}

void TimePlot::legend(const std::vector<std::pair<std::string, cv::Scalar>>& entries) {
  int width = 0;
  for (const auto& e : entries) width += 40 + 9 * static_cast<int>(e.first.size());
  // Right-aligned, but never over the y label drawn at the same height on the left.
  const int label_end = 8 + cv::getTextSize(yl_, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, nullptr).width + 40;
  int x = std::max({left_, label_end, w_ - right_ - width});
  const int y = top_ - 14;
  for (const auto& [label, c] : entries) {
    cv::rectangle(img_, {x, y - 6}, {x + 18, y + 2}, c, cv::FILLED);
    cv::putText(img_, label, {x + 24, y + 2}, cv::FONT_HERSHEY_SIMPLEX, 0.45, colors::dark, 1, cv::LINE_AA);
    x += 40 + 9 * static_cast<int>(label.size());
  }
}

cv::Mat& TimePlot::finish() {
  char buf[32];
  const double xs = nice_step(x1_ - x0_, 20), ys = nice_step(y1_ - y0_, 5);
  for (double x = std::ceil(x0_ / xs) * xs; x <= x1_ + 1e-9; x += xs) {
    cv::line(img_, px(x, y0_), px(x, y0_) + cv::Point(0, 5), colors::dark, 1);
    std::snprintf(buf, sizeof buf, "%g", x);
    cv::putText(img_, buf, px(x, y0_) + cv::Point(-10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, colors::dark, 1, cv::LINE_AA);
  }
  for (double y = std::ceil(y0_ / ys) * ys; y <= y1_ + 1e-9; y += ys) {
    cv::line(img_, px(x0_, y), px(x1_, y), colors::light, 1);
    std::snprintf(buf, sizeof buf, "%g", std::abs(y) < 1e-12 ? 0.0 : y);
    cv::putText(img_, buf, px(x0_, y) + cv::Point(-48, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, colors::dark, 1, cv::LINE_AA);
  }
  cv::rectangle(img_, px(x0_, y1_), px(x1_, y0_), colors::dark, 1);
  cv::putText(img_, title_, {left_, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.7, colors::dark, 2, cv::LINE_AA);
  cv::putText(img_, xl_, {(w_ - 9 * static_cast<int>(xl_.size())) / 2, h_ - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              colors::dark, 1, cv::LINE_AA);
  cv::putText(img_, yl_, {8, top_ - 14}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colors::dark, 1, cv::LINE_AA);
  return img_;
}

}  // namespace fsd::app
