// SPDX-License-Identifier: MIT
#pragma once
// Classical cone detector: HSV colour segmentation, connected components, and the
// grouping of the body parts a stripe splits a cone into (one stripe: two parts, big
// orange with two stripes: three parts). The stripe edges and the base give the
// keypoints in ConeKeypointModel order: each part's side edges (over its rows) and top
// and bottom boundaries (over its columns; they are tilted for off-axis cones) are
// fitted by least squares and intersected, so the corners are sub-pixel. A cone whose stripe is
// not resolved (one part) is reported with its box only (the fitter's depth-only mode).
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/perception/detection.hpp"

namespace fsd::vision {

/// Hue range in OpenCV units (0..180).
struct HueRange {
  int lo = 0, hi = 0;
};

struct ColourDetectorOptions {
  HueRange blue{100, 130};
  HueRange yellow{20, 35};
  HueRange orange{3, 17};
  int min_saturation = 130;  ///< 0..255
  int min_value = 120;       ///< 0..255 (the darkened base plate is below this)
  int min_part_area_px = 6;
  int min_cone_height_px = 8;
  double max_gap_rel = 1.0;  ///< max vertical gap between parts (a stripe), relative to the taller part
  int border_margin_px = 1;  ///< cones touching the image border are dropped (cut keypoints)

  bool valid(std::string* why = nullptr) const;
};

class ColourConeDetector final : public perception::ConeDetector {
 public:
  /// Invalid options are an error naming the field.
  static Expected<ColourConeDetector> create(const ColourDetectorOptions& options);
  /// Default options.
  ColourConeDetector() = default;
  Status detect(const perception::ImageView& image, std::vector<perception::Detection>& out) override;
  Status detect(const cv::Mat& bgr, std::vector<perception::Detection>& out);

 private:
  explicit ColourConeDetector(const ColourDetectorOptions& options) : options_(options) {}

  struct Part {
    int label, x, y, w, h, area;
    int colour;  ///< 0 blue, 1 yellow, 2 orange
  };
  void parts_of(const cv::Mat& mask, int colour);
  bool edge_fit(const Part& p, Eigen::Vector2d corners[4]) const;
  // detect(): coloured parts, stacked into cones, each cone's box, colour and keypoints.
  void find_parts(const cv::Mat& bgr);
  void link_stacked_parts(std::vector<int>& below, std::vector<int>& above) const;
  bool cone_detection(const std::vector<const Part*>& chain, int W, int H, perception::Detection& d) const;
  void add_keypoints(const std::vector<const Part*>& chain, perception::Detection& d) const;

  ColourDetectorOptions options_;
  cv::Mat hsv_, mask_, labels_[3], stats_, centroids_;
  std::vector<Part> parts_;
};

}  // namespace fsd::vision
