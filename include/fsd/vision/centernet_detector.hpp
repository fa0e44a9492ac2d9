// SPDX-License-Identifier: MIT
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

/// Options for the model shipped in data/models/cone_centernet.onnx (tools/train/,
/// model card data/models/cone_centernet.md): 512×320 BGR input scaled to [0, 1], stride 4,
/// sigmoid heatmaps (blue, yellow, orange small, orange big), 11 keypoint offsets.
/// Score threshold 0.4, chosen on the validation split (`fsd-dataset evaluate --split
/// validation --sweep ...`): it maximises the worst per-class precision / recall there
/// (0.955; 0.3 left small orange precision at 0.892, 0.45 drops its recall to 0.945).
inline CenterNetDetectorOptions cone_net_options() {
  CenterNetDetectorOptions o;
  o.input_width = 512;
  o.input_height = 320;
  o.swap_rb = false;  // trained on BGR, the renderer's and OpenCV's order
  o.decoder.stride = 4.0;
  o.decoder.score_threshold = 0.4f;
  return o;
}

class CenterNetDetector final : public perception::ConeDetector {
 public:
  /// not_found for a missing file, parse_error for a file cv::dnn cannot read,
  /// invalid_argument for impossible options. Keypoints beyond the detected cone size's
/// model (a small cone has 7 of the 11) are marked invalid.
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
