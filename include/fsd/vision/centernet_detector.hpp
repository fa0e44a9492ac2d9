#pragma once
// CenterNet cone detector on cv::dnn: loads an ONNX model and decodes its heads with
// perception::CenterNetDecoder. The model must have four outputs (heatmap, size,
// offset, keypoints; names configurable) in NCHW layout at input / stride resolution.
#include <opencv2/dnn.hpp>

#include <memory>
#include <string>
#include <vector>

#include "fsd/core/status.hpp"
#include "fsd/perception/centernet_decoder.hpp"
#include "fsd/perception/detection.hpp"

namespace fsd::vision {

struct CenterNetDetectorOptions {
  int input_width = 1024, input_height = 640;  ///< network input size [px]
  double scale = 1.0 / 255.0;                   ///< pixel scaling before the network
  bool swap_rb = true;                          ///< BGR image -> RGB network input
  std::vector<std::string> output_names{"heatmap", "size", "offset", "keypoints"};
  perception::CenterNetOptions decoder;         ///< decoder.stride = input / output size
};

class CenterNetDetector final : public perception::ConeDetector {
 public:
  /// not_found for a missing file, parse_error for a file cv::dnn cannot read,
  /// invalid_argument for impossible options.
  static Expected<std::unique_ptr<CenterNetDetector>> load(const std::string& onnx_path,
                                                           CenterNetDetectorOptions options = {});
  Status detect(const perception::ImageView& image, std::vector<perception::Detection>& out) override;

 private:
  CenterNetDetector(cv::dnn::Net net, CenterNetDetectorOptions options);
  cv::dnn::Net net_;
  CenterNetDetectorOptions options_;
  perception::CenterNetDecoder decoder_;
  std::vector<cv::Mat> outputs_;
};

}  // namespace fsd::vision
