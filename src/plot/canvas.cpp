// SPDX-License-Identifier: MIT
#include "fsd/plot/canvas.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fsd::plot {

cv::Scalar cone_color(ConeColor c) {
  switch (c) {
    case ConeColor::blue: return colors::blue;
    case ConeColor::yellow: return colors::yellow;
    case ConeColor::orange_small:
    case ConeColor::orange_big: return colors::orange;
    case ConeColor::unknown: return colors::grey;
  }
  return colors::grey;
}

Canvas::Canvas(BoundingBox world, int width_px, int margin_px, int title_px)
    : world_(world), margin_(margin_px), title_(title_px) {
  if (world_.empty()) world_ = {{-10, -10}, {10, 10}};
  const Eigen::Vector2d size = (world_.max - world_.min).cwiseMax(Eigen::Vector2d(5.0, 5.0));
  world_.max = world_.min + size;
  scale_ = (width_px - 2.0 * margin_) / size.x();
  // Keep very tall layouts (e.g. a long straight drawn vertically) on screen.
  const int max_height = 1600;
  if (size.y() * scale_ + 2 * margin_ + title_ > max_height)
    scale_ = (max_height - 2.0 * margin_ - title_) / size.y();
  const int w = static_cast<int>(std::ceil(size.x() * scale_ + 2 * margin_));
  const int h = static_cast<int>(std::ceil(size.y() * scale_ + 2 * margin_ + title_));
  img_ = cv::Mat(std::max(h, 200), std::max(w, 400), CV_8UC3, colors::white);
}

cv::Point Canvas::px(const Eigen::Vector2d& p) const {
  const double u = margin_ + (p.x() - world_.min.x()) * scale_;
  const double v = img_.rows - margin_ - (p.y() - world_.min.y()) * scale_;
  return {static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))};
}

void Canvas::line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const cv::Scalar& c, int t) {
  cv::line(img_, px(a), px(b), c, t, cv::LINE_AA);
}

void Canvas::polyline(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& c, int t, bool closed) {
  if (pts.size() < 2) return;
  std::vector<cv::Point> p;
  p.reserve(pts.size());
  for (const auto& q : pts) p.push_back(px(q));
  cv::polylines(img_, p, closed, c, t, cv::LINE_AA);
}

void Canvas::dot(const Eigen::Vector2d& p, int r, const cv::Scalar& c, bool filled) {
  cv::circle(img_, px(p), r, c, filled ? cv::FILLED : 2, cv::LINE_AA);
  if (filled) cv::circle(img_, px(p), r, colors::dark, 1, cv::LINE_AA);
}

void Canvas::arrow(const Eigen::Vector2d& from, double yaw, double length_m, const cv::Scalar& c, int t) {
  const Eigen::Vector2d to = from + length_m * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  cv::arrowedLine(img_, px(from), px(to), c, t, cv::LINE_AA, 0, 0.3);
}

void Canvas::text(const std::string& s, cv::Point at, double scale, const cv::Scalar& c, int t) {
  cv::putText(img_, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, t, cv::LINE_AA);
}

void Canvas::title(const std::string& s) { text(s, {margin_, title_ - 12}, 0.8, colors::dark, 2); }

void Canvas::grid(double step) {
  for (double x = std::ceil(world_.min.x() / step) * step; x <= world_.max.x(); x += step)
    line({x, world_.min.y()}, {x, world_.max.y()}, colors::light, 1);
  for (double y = std::ceil(world_.min.y() / step) * step; y <= world_.max.y(); y += step)
    line({world_.min.x(), y}, {world_.max.x(), y}, colors::light, 1);
}

void Canvas::scale_bar() {
  // Largest of 1/2/5 x 10^k metres that is at most a fifth of the width.
  const double target = (img_.cols - 2.0 * margin_) / scale_ / 5.0;
  double len = 1.0;
  for (double base = 1.0; base < 1e5; base *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (m * base <= target) len = m * base;
  const cv::Point a(margin_, img_.rows - 20), b(margin_ + static_cast<int>(len * scale_), img_.rows - 20);
  cv::line(img_, a, b, colors::dark, 3);
  cv::line(img_, a + cv::Point(0, -6), a + cv::Point(0, 6), colors::dark, 2);
  cv::line(img_, b + cv::Point(0, -6), b + cv::Point(0, 6), colors::dark, 2);
  text(std::to_string(static_cast<int>(len)) + " m", b + cv::Point(10, 6), 0.6);
}

void Canvas::legend(const std::vector<std::pair<std::string, cv::Scalar>>& entries) {
  // Right-aligned rows in the bottom margin, so it never covers data. The bottom row sits
  // right of the scale bar (200 px); entries that do not fit wrap onto full-width rows
  // above it, 22 px apart (a 60 px margin holds two rows). Rows fill from the last entry.
  auto entry_px = [](const std::string& label) { return 30 + 11 * static_cast<int>(label.size()); };
  const int full = std::max(1, img_.cols - 2 * margin_);
  const int bottom = std::max(1, full - 200);
  std::vector<std::pair<std::size_t, int>> rows;  // bottom row first: first entry, width
  for (std::size_t i = entries.size(); i-- > 0;) {
    const int w = entry_px(entries[i].first);
    const int room = rows.size() == 1 ? bottom : full;  // of the row being filled
    if (rows.empty() || rows.back().second + w > room) rows.push_back({i, 0});
    rows.back().first = i;
    rows.back().second += w;
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::size_t end = r == 0 ? entries.size() : rows[r - 1].first;
    int x = std::max(margin_ + (r == 0 ? 200 : 0), img_.cols - margin_ - rows[r].second);
    const int y = img_.rows - 20 - 22 * static_cast<int>(r);
    for (std::size_t i = rows[r].first; i < end; ++i) {
      const auto& [label, c] = entries[i];
      cv::circle(img_, {x, y}, 7, c, cv::FILLED, cv::LINE_AA);
      cv::circle(img_, {x, y}, 7, colors::dark, 1, cv::LINE_AA);
      text(label, {x + 14, y + 6}, 0.55);
      x += entry_px(label);
    }
  }
}

void Canvas::track(const Track& t) {
  if (t.centerline) {
    std::vector<Eigen::Vector2d> c;
    for (const auto& p : *t.centerline) c.emplace_back(p.x, p.y);
    polyline(c, colors::grey, 1, t.closed);
  }
  for (const auto& l : t.timekeeping) line(l.a, l.b, colors::green, 3);
  for (const auto& p : t.virtual_boundary) {
    const cv::Point q = px(p);
    cv::drawMarker(img_, q, colors::grey, cv::MARKER_TILTED_CROSS, 10, 2);
  }
  // Cone radius on screen: real base size when zoomed in, at least a few pixels.
  const int small = std::max(3, static_cast<int>(std::lround(0.114 * scale_)));
  const int big = std::max(5, static_cast<int>(std::lround(0.143 * scale_ * 1.4)));
  for (ConeColor c : kAllConeColors)
    for (const auto& cone : t.of(c)) dot(cone.position, c == ConeColor::orange_big ? big : small, cone_color(c));
  arrow(t.start.translation(), t.start.yaw, 4.0, colors::red, 3);
}

bool Canvas::save(const std::filesystem::path& png) const {
  try {
    return cv::imwrite(png.string(), img_);
  } catch (const cv::Exception&) {
    return false;
  }
}

}  // namespace fsd::plot
