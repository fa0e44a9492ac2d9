// SPDX-License-Identifier: MIT
#pragma once
// A small line chart for fsd-sim's report: axes with round ticks and labels in their
// units, a title, shaded intervals, vertical markers and line series with a legend.
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace fsd::app {

class TimePlot {
 public:
  /// x in [x0, x1], y in [y0, y1]; the image is width x height pixels.
  TimePlot(int width, int height, double x0, double x1, double y0, double y1, std::string title,
           std::string x_label, std::string y_label);

  void shade(double xa, double xb, const cv::Scalar& c);
  void vline(double x, const cv::Scalar& c, const std::string& label = {});
  void series(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& c, int thickness = 1);
  /// Legend entries drawn in a row at the top right (call after the data).
  void legend(const std::vector<std::pair<std::string, cv::Scalar>>& entries);
  /// Draws the axes, ticks and labels on top; returns the image.
  cv::Mat& finish();

  /// A round tick step (1, 2, 5 x 10^k) giving about `n` ticks over `span`.
  static double nice_step(double span, int n);

 private:
  cv::Point px(double x, double y) const;
  int w_, h_, left_ = 80, right_ = 30, top_ = 60, bottom_ = 55;
  double x0_, x1_, y0_, y1_;
  std::string title_, xl_, yl_;
  cv::Mat img_;
};

}  // namespace fsd::app
