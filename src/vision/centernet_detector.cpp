// SPDX-License-Identifier: MIT
#include "fsd/vision/centernet_detector.hpp"

#include <filesystem>
#include <utility>

#include "fsd/vision/opencv_views.hpp"

namespace fsd::vision {

CenterNetDetector::CenterNetDetector(cv::dnn::Net net, CenterNetDetectorOptions options)
    : net_(std::move(net)),
      options_(std::move(options)),
      decoder_(perception::CenterNetDecoder::create(options_.decoder).value()) {}  // load() checked them

Expected<std::unique_ptr<CenterNetDetector>> CenterNetDetector::load(const std::string& onnx_path,
                                                                     CenterNetDetectorOptions options) {
  std::string why;
  if (options.input_width <= 0 || options.input_height <= 0 || options.output_names.size() != 4 ||
      !options.decoder.valid(&why))
    return Status(StatusCode::invalid_argument, why.empty() ? "need a positive input size and 4 output names" : why);
  std::error_code ec;
  if (onnx_path.empty() || !std::filesystem::is_regular_file(onnx_path, ec))
    return Status(StatusCode::not_found, "no ONNX model at '" + onnx_path + "'");
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(onnx_path);
  } catch (const cv::Exception& e) {
    return Status(StatusCode::parse_error, "cannot read ONNX model '" + onnx_path + "': " + e.what());
  }
  if (net.empty()) return Status(StatusCode::parse_error, "empty network in '" + onnx_path + "'");
  return std::unique_ptr<CenterNetDetector>(new CenterNetDetector(std::move(net), std::move(options)));
}

Status CenterNetDetector::detect(const perception::ImageView& image, std::vector<perception::Detection>& out) {
  out.clear();
  if (image.empty()) return Status(StatusCode::invalid_argument, "empty image");
  try {
    const cv::Mat blob = cv::dnn::blobFromImage(as_mat(image), options_.scale,
                                                cv::Size(options_.input_width, options_.input_height), cv::Scalar(),
                                                options_.swap_rb, false);
    net_.setInput(blob);
    net_.forward(outputs_, options_.output_names);
  } catch (const cv::Exception& e) {
    return Status(StatusCode::internal, std::string("network inference failed: ") + e.what());
  }
  const auto view = [](const cv::Mat& m) -> perception::TensorView {
    if (m.dims != 4 || m.type() != CV_32F || m.size[0] != 1) return {};
    return {m.ptr<float>(), m.size[1], m.size[2], m.size[3]};
  };
  perception::CenterNetHeads heads{view(outputs_[0]), view(outputs_[1]), view(outputs_[2]), view(outputs_[3])};
  if (heads.heatmap.empty()) return Status(StatusCode::invalid_argument, "network heads are not 1 x C x H x W float");
  Status s = decoder_.decode(heads, out);
  if (!s.ok()) return s;
  // Network input pixels -> image pixels.
  const double sx = static_cast<double>(image.width) / options_.input_width;
  const double sy = static_cast<double>(image.height) / options_.input_height;
  for (perception::Detection& d : out) {
    d.box = {d.box.x0 * sx, d.box.y0 * sy, d.box.x1 * sx, d.box.y1 * sy};
    for (auto& k : d.keypoints) k = Eigen::Vector2d(k.x() * sx, k.y() * sy);
    // The keypoint head has the big cone's 11 channels; a small cone uses the first 7.
    const std::size_t n = perception::ConeKeypointModel::of(perception::cone_size(d.colour())).count;
    for (std::size_t k = n; k < d.keypoint_valid.size(); ++k) d.keypoint_valid[k] = false;
  }
  return {};
}

}  // namespace fsd::vision
