// SPDX-License-Identifier: MIT
#pragma once
// A PNG canvas in world metres (x right, y up): the track and run figures of the apps
// (fsd-sim's report, fsd-track plot) and the tests' failure figures.
#include <Eigen/Core>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "fsd/core/cone.hpp"
#include "fsd/core/track.hpp"

namespace fsd::plot {

/// BGR colours used consistently across plots.
namespace colors {
inline const cv::Scalar blue{200, 90, 20}, yellow{0, 200, 240}, orange{0, 140, 255},
    grey{150, 150, 150}, dark{40, 40, 40}, red{40, 40, 220}, green{60, 160, 60},
    light{235, 235, 235}, white{255, 255, 255}, purple{160, 60, 150};
}  // namespace colors

cv::Scalar cone_color(ConeColor c);

class Canvas {
 public:
  /// Fits `world` into an image `width_px` wide (height follows the aspect
  /// ratio), leaving `margin_px` around and `title_px` on top for a title.
  Canvas(BoundingBox world, int width_px = 1400, int margin_px = 50, int title_px = 50);

  cv::Point px(const Eigen::Vector2d& p) const;
  double px_per_m() const { return scale_; }

  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const cv::Scalar& c, int thickness = 2);
  void polyline(const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& c, int thickness = 2,
                bool closed = false);
  void dot(const Eigen::Vector2d& p, int radius_px, const cv::Scalar& c, bool filled = true);
  void arrow(const Eigen::Vector2d& from, double yaw, double length_m, const cv::Scalar& c,
             int thickness = 3);
  void text(const std::string& s, cv::Point at, double scale = 0.6, const cv::Scalar& c = colors::dark,
            int thickness = 1);
  void title(const std::string& s);
  /// Light grid every `step_m` metres.
  void grid(double step_m);
  /// Scale bar with a round length, bottom left.
  void scale_bar();
  /// Legend entries (label, colour) as coloured dots in the bottom margin.
  void legend(const std::vector<std::pair<std::string, cv::Scalar>>& entries);
  /// Cones in their colours, virtual boundary, timekeeping, centerline, start pose.
  void track(const Track& t);

  bool save(const std::filesystem::path& png) const;
  cv::Mat& image() { return img_; }

 private:
  BoundingBox world_;
  double scale_ = 1.0;
  int margin_, title_;
  cv::Mat img_;
};

}  // namespace fsd::plot
