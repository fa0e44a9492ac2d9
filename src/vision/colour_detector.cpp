// SPDX-License-Identifier: MIT
#include "fsd/vision/colour_detector.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "fsd/perception/cone_model.hpp"
#include "fsd/vision/opencv_views.hpp"

namespace fsd::vision {

using perception::Detection;

bool ColourDetectorOptions::valid(std::string* why) const {
  const auto fail = [&](const char* m) { if (why) *why = m; return false; };
  for (const HueRange& r : {blue, yellow, orange})
    if (r.lo < 0 || r.hi > 180 || r.lo > r.hi) return fail("hue ranges must be 0 <= lo <= hi <= 180");
  if (min_saturation < 0 || min_saturation > 255 || min_value < 0 || min_value > 255)
    return fail("saturation/value thresholds must be in 0..255");
  if (min_part_area_px < 1 || min_cone_height_px < 1) return fail("minimum sizes must be >= 1");
  if (!(max_gap_rel >= 0.0)) return fail("max_gap_rel must be >= 0");
  if (border_margin_px < 0) return fail("border_margin_px must be >= 0");
  return true;
}

Expected<ColourConeDetector> ColourConeDetector::create(const ColourDetectorOptions& options) {
  std::string why;
  if (!options.valid(&why)) return Status(StatusCode::invalid_argument, "ColourDetectorOptions: " + why);
  return ColourConeDetector(options);
}

Status ColourConeDetector::detect(const perception::ImageView& image, std::vector<Detection>& out) {
  out.clear();
  if (image.empty() || image.stride < static_cast<std::size_t>(image.width) * 3)
    return Status(StatusCode::invalid_argument, "empty image");
  return detect(as_mat(image), out);
}

void ColourConeDetector::parts_of(const cv::Mat& mask, int colour) {
  cv::Mat& labels = labels_[colour];
  const int n = cv::connectedComponentsWithStats(mask, labels, stats_, centroids_, 8, CV_32S);
  for (int i = 1; i < n; ++i) {
    const int* s = stats_.ptr<int>(i);
    if (s[cv::CC_STAT_AREA] < options_.min_part_area_px) continue;
    parts_.push_back({i, s[cv::CC_STAT_LEFT], s[cv::CC_STAT_TOP], s[cv::CC_STAT_WIDTH], s[cv::CC_STAT_HEIGHT],
                      s[cv::CC_STAT_AREA], colour});
  }
}

namespace {

/// Least-squares line v = a + b u through (u_i, v_i); with fewer than 3 samples (or no
/// spread in u) the constant mean.
struct Line {
  double a = 0.0, b = 0.0;
  double at(double u) const noexcept { return a + b * u; }
};
struct LineFit {
  double n = 0, su = 0, suu = 0, sv = 0, suv = 0;
  void add(double u, double v) noexcept {
    n += 1;
    su += u;
    suu += u * u;
    sv += v;
    suv += u * v;
  }
  Line line() const noexcept {
    const double det = n * suu - su * su;
    if (n < 3 || std::abs(det) < 1e-9) return {sv / n, 0.0};
    const double b = (n * suv - su * sv) / det;
    return {(sv - b * su) / n, b};
  }
};

/// Corner where the side line x = side.a + side.b y meets the boundary y = edge.a + edge.b x.
Eigen::Vector2d corner(const Line& side, const Line& edge) {
  const double den = 1.0 - edge.b * side.b;
  const double y = std::abs(den) > 1e-9 ? (edge.a + edge.b * side.a) / den : edge.a;
  return {side.at(y), y};
}

}  // namespace

/// The four sub-pixel edge lines of a part. OpenCV's pixel convention: pixel x covers
/// [x - 0.5, x + 0.5). Sides are fitted over the inner rows (the first and last rows
/// are cut by the tilted top and bottom boundaries of an off-axis cone), the top and
/// bottom boundaries over the central columns.
bool ColourConeDetector::edge_fit(const Part& p, Eigen::Vector2d corners[4]) const {
  const cv::Mat& labels = labels_[p.colour];
  LineFit left, right, top, bottom;
  const int r0 = p.h >= 5 ? p.y + 1 : p.y, r1 = p.h >= 5 ? p.y + p.h - 2 : p.y + p.h - 1;
  for (int y = r0; y <= r1; ++y) {
    const int* row = labels.ptr<int>(y);
    int lo = -1, hi = -1;
    for (int x = p.x; x < p.x + p.w; ++x)
      if (row[x] == p.label) {
        if (lo < 0) lo = x;
        hi = x;
      }
    if (lo < 0) continue;
    left.add(y, lo - 0.5);
    right.add(y, hi + 0.5);
  }
  if (left.n < 1) return false;
  const Line l = left.line(), r = right.line();
  // Central columns between the side lines at mid-height.
  const double ym = p.y + 0.5 * p.h, xl = l.at(ym), xr = r.at(ym);
  const int c0 = static_cast<int>(std::ceil(xl + 0.25 * (xr - xl))), c1 = static_cast<int>(std::floor(xr - 0.25 * (xr - xl)));
  for (int x = std::max(c0, p.x); x <= std::min(c1, p.x + p.w - 1); ++x) {
    int lo = -1, hi = -1;
    for (int y = p.y; y < p.y + p.h; ++y)
      if (labels.at<int>(y, x) == p.label) {
        if (lo < 0) lo = y;
        hi = y;
      }
    if (lo < 0) continue;
    top.add(x, lo - 0.5);
    bottom.add(x, hi + 0.5);
  }
  if (top.n < 1) {  // too narrow: horizontal boundaries at the bounding box
    top.add(p.x + 0.5 * p.w, p.y - 0.5);
    bottom.add(p.x + 0.5 * p.w, p.y + p.h - 0.5);
  }
  const Line t = top.line(), b = bottom.line();
  corners[0] = corner(l, t);  // top-left
  corners[1] = corner(r, t);  // top-right
  corners[2] = corner(l, b);  // bottom-left
  corners[3] = corner(r, b);  // bottom-right
  return corners[0].allFinite() && corners[1].allFinite() && corners[2].allFinite() && corners[3].allFinite();
}

void ColourConeDetector::find_parts(const cv::Mat& bgr) {
  cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
  parts_.clear();
  const HueRange ranges[3] = {options_.blue, options_.yellow, options_.orange};
  for (int c = 0; c < 3; ++c) {
    cv::inRange(hsv_, cv::Scalar(ranges[c].lo, options_.min_saturation, options_.min_value),
                cv::Scalar(ranges[c].hi, 255, 255), mask_);
    parts_of(mask_, c);
  }
}

/// Parts of one cone: same colour, stacked, the upper one centred over the lower one, no
/// wider than it, and separated by at most a stripe-sized gap. Each upper part takes the
/// nearest free lower part (parts_ sorted top to bottom).
void ColourConeDetector::link_stacked_parts(std::vector<int>& below, std::vector<int>& above) const {
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    const Part& u = parts_[i];
    double best_gap = 1e9;
    int best = -1;
    for (std::size_t j = 0; j < parts_.size(); ++j) {
      const Part& l = parts_[j];
      if (j == i || l.colour != u.colour || above[j] >= 0) continue;
      const int gap = l.y - (u.y + u.h);
      if (gap < 0 || gap > options_.max_gap_rel * std::max(l.h, u.h) + 2) continue;
      const double uc = u.x + 0.5 * u.w;
      if (uc < l.x || uc > l.x + l.w || u.w > 1.2 * l.w + 2) continue;
      if (gap < best_gap) {
        best_gap = gap;
        best = static_cast<int>(j);
      }
    }
    if (best >= 0) {
      below[i] = best;
      above[static_cast<std::size_t>(best)] = static_cast<int>(i);
    }
  }
}

/// A cone from its parts (top part first): its box and colour; false when it is too small
/// or cut by the image border.
bool ColourConeDetector::cone_detection(const std::vector<const Part*>& chain, int W, int H,
                                        Detection& d) const {
  const int m = options_.border_margin_px;
  int x0 = W, y0 = H, x1 = 0, y1 = 0;
  for (const Part* p : chain) {
    x0 = std::min(x0, p->x);
    y0 = std::min(y0, p->y);
    x1 = std::max(x1, p->x + p->w);
    y1 = std::max(y1, p->y + p->h);
  }
  if (y1 - y0 < options_.min_cone_height_px) return false;
  if (x0 < m || y0 < m || x1 > W - m || y1 > H - m) return false;  // cut by the border
  const int colour = chain.front()->colour;
  ConeColor cc = colour == 0 ? ConeColor::blue : colour == 1 ? ConeColor::yellow : ConeColor::orange_small;
  if (colour == 2 && chain.size() >= 3) cc = ConeColor::orange_big;
  const std::size_t stripes = chain.size() - 1;
  const std::size_t expected = cc == ConeColor::orange_big ? 2u : 1u;

  d.box = {x0 - 0.5, y0 - 0.5, x1 - 0.5, y1 - 0.5};
  d.score = 0.9f;
  d.colour_scores.fill(0.025f);
  d.colour_scores[static_cast<std::size_t>(cc)] = 0.9f;
  if (stripes == expected) add_keypoints(chain, d);
  return true;
}

/// Keypoints from the corners of every part (a cone with its expected stripes): the tip,
/// the four corners of each stripe from the ground up, the two base corners.
void ColourConeDetector::add_keypoints(const std::vector<const Part*>& chain, Detection& d) const {
  // Corners of every part, top part first.
  Eigen::Vector2d c[3][4];
  bool ok = chain.size() <= 3;
  for (std::size_t i = 0; ok && i < chain.size(); ++i) ok = edge_fit(*chain[i], c[i]);
  if (!ok) return;
  const std::size_t P = chain.size(), stripes = P - 1;
  std::size_t k = 0;
  // Tip: centre of the flat top, on the top row's edge (the top is only a few
  // pixels wide, so no boundary line is fitted there).
  const double tip_y = chain[0]->y - 0.5;
  d.keypoints[k++] = {0.5 * (c[0][0].x() + c[0][1].x()), tip_y};
  // Model stripe s counts from the ground: between chain[P-1-s] (below) and chain[P-2-s] (above).
  for (std::size_t st = 0; st < stripes; ++st) {
    const auto& below = c[P - 1 - st];
    const auto& above = c[P - 2 - st];
    d.keypoints[k++] = below[0];  // lower-left: top-left of the part below
    d.keypoints[k++] = below[1];
    d.keypoints[k++] = above[2];  // upper-left: bottom-left of the part above
    d.keypoints[k++] = above[3];
  }
  d.keypoints[k++] = c[P - 1][2];  // base
  d.keypoints[k++] = c[P - 1][3];
  for (std::size_t i = 0; i < k; ++i) d.keypoint_valid[i] = true;
}

Status ColourConeDetector::detect(const cv::Mat& bgr, std::vector<Detection>& out) {
  out.clear();
  if (bgr.empty() || bgr.type() != CV_8UC3) return Status(StatusCode::invalid_argument, "expected a non-empty CV_8UC3 image");
  find_parts(bgr);
  std::sort(parts_.begin(), parts_.end(), [](const Part& a, const Part& b) { return a.y < b.y; });
  std::vector<int> below(parts_.size(), -1), above(parts_.size(), -1);
  link_stacked_parts(below, above);
  for (std::size_t top = 0; top < parts_.size(); ++top) {
    if (above[top] >= 0) continue;  // not the top part of a cone
    std::vector<const Part*> chain;
    for (int k = static_cast<int>(top); k >= 0; k = below[static_cast<std::size_t>(k)]) chain.push_back(&parts_[static_cast<std::size_t>(k)]);
    Detection d;
    if (cone_detection(chain, bgr.cols, bgr.rows, d)) out.push_back(d);
  }
  return {};
}

}  // namespace fsd::vision
