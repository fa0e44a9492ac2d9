// SPDX-License-Identifier: MIT
#pragma once
// Camera perception in the simulator loop (`fsd-sim --perception camera`): instead of the
// simulator's statistical cone detector, every detection frame is produced from rendered
// images. Two near cameras (±27.5° yaw, 125° together, slightly overlapping) render the
// true cones around the car's true pose at the frame's capture time with stereo depth;
// the classical colour detector (or the CenterNet model through cv::dnn, `--detector net`),
// depth clustering and the ConeFitter locate the cones,
// the deduplicator merges the overlap. The simulator keeps the frame's schedule and
// latency; only its cone list is replaced. fsd::sim and fsd::vision never include each
// other: this module joins them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "fsd/perception/cone_fitter.hpp"
#include "fsd/perception/dedup.hpp"
#include "fsd/perception/depth_cluster.hpp"
#include "fsd/perception/reference_cameras.hpp"
#include "fsd/sim/cone_contact.hpp"
#include "fsd/sim/driver.hpp"
#include "fsd/sim/sensor_suite.hpp"
#include "fsd/vision/centernet_detector.hpp"
#include "fsd/vision/colour_detector.hpp"
#include "fsd/vision/opencv_views.hpp"
#include "fsd/vision/synthetic_camera.hpp"
#include "fsd/closed_loop/camera_scene.hpp"

namespace fsd::closed_loop {

struct CameraPerceptionOptions {
  /// Image scale relative to the 1920×1200 near cameras (0.5: 960×600, ~4× faster;
  /// a 20 m cone is then ~11 px tall, still found by the colour detector).
  double image_scale = 0.5;
  /// Cones farther away are not rendered: the stereo depth noise grows with range², and
  /// beyond this the fits err by more than FastSLAM's association gate, so it duplicates
  /// cones (docs/decisions/stack-defaults.md).
  double max_range_m = 18.0;
  double yaw_rad = 27.5 * M_PI / 180.0;
  double match_radius_m = 1.0;    ///< a fitted cone within this of a true cone is that cone (stats only)
  std::uint32_t seed = 1;
  /// Empty: the classical colour detector. Else the CenterNet ONNX model to run through
  /// cv::dnn (`--detector net`; data/models/cone_centernet.onnx, cone_net_options()).
  std::string net_model_path;
  /// Keypoint sigma the ConeFitter assumes for the net's keypoints [px at image_scale]. The
  /// shipped model's error at 960×600 has a median of ~1.2 px but a long tail (p90 ~4.3 px,
  /// fsd-dataset evaluate); the fitter's default 2 px made fits over-confident and FastSLAM
  /// duplicated cones.
  double net_keypoint_sigma_px = 4.0;
};

/// What the cameras found, against the true cones in view.
struct CameraPerceptionStats {
  long frames = 0, cones_in_view = 0, cones_reported = 0, cones_matched = 0, false_cones = 0;
  long colour_errors = 0, failed_fits = 0;
  std::vector<double> position_error_m;  ///< per matched cone
  std::vector<double> nees;              ///< per matched cone: e' P^-1 e (2 DoF: median 1.39 if consistent)
  std::vector<double> frame_ms;          ///< render + detect + fit + dedup, both cameras

  static double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[static_cast<std::size_t>(k)];
  }
  double recall() const { return cones_in_view ? double(cones_matched) / double(cones_in_view) : 0.0; }
};

/// Wraps a driver (normally the SLAM driver): cone frames are re-made from rendered images.
template <typename Inner>
class CameraPerceptionDriver {
 public:
  CameraPerceptionDriver(Inner& inner, const Track& track, const CameraPerceptionOptions& o = {})
      : inner_(inner), o_(o), world_(sim::world_cones(track)) {
    for (int c = 0; c < 2; ++c) {
      vision::SyntheticCameraOptions so;
      so.seed = o.seed * 2u + static_cast<std::uint32_t>(c);
      const auto cam = perception::paper_near_camera(c == 0 ? o.yaw_rad : -o.yaw_rad, o.image_scale);
      auto renderer = vision::SyntheticCamera::create(cam, so);
      const auto noise = o.net_model_path.empty() ? perception::KeypointNoise{} : perception::KeypointNoise(o.net_keypoint_sigma_px);
      auto fitter = perception::ConeFitter::create(cam, perception::ConeFitterOptions{}, noise, noise);
      if (!renderer || !fitter) {
        construction_ = renderer ? fitter.error() : renderer.error();
        return;
      }
      cameras_.push_back(std::move(*renderer));
      fitters_.push_back(std::move(*fitter));
    }
    if (!o.net_model_path.empty()) {
      auto net = vision::CenterNetDetector::load(o.net_model_path, vision::cone_net_options());
      if (net)
        net_ = std::move(*net);
      else
        net_status_ = net.error();
    }
  }

  /// Construction problems (bad camera options), before the run.
  Status status() const {
    return construction_.ok() ? net_status_ : construction_;
  }

  sim::VehicleCommand step(const sim::DriverInput& in) {
    truth_.push(in.t_s, in.truth.pose);
    if (!in.sensors || in.sensors->cones.empty()) return inner_.step(in);
    frame_ = *in.sensors;
    for (auto& d : frame_.cones) perceive(d);
    sim::DriverInput out = in;
    out.sensors = &frame_;
    return inner_.step(out);
  }
  void request_stop() { inner_.request_stop(); }

  const CameraPerceptionStats& stats() const noexcept { return stats_; }

 private:
  void perceive(sim::ConeDetection& d) {
    const auto t0 = std::chrono::steady_clock::now();
    cones_around(world_, truth_.at(d.t_s), o_.max_range_m, scene_, &scene_truth_);
    measurements_.clear();
    in_view_.assign(scene_.size(), 0);
    for (std::size_t k = 0; k < cameras_.size(); ++k) {
      if (!cameras_[k].render(scene_, image_).ok()) continue;
      for (std::size_t j : image_.truth_cone) in_view_[j] = 1;
      detections_.clear();
      perception::ConeDetector& detector = net_ ? static_cast<perception::ConeDetector&>(*net_) : detector_;
      if (!detector.detect(vision::image_view(image_.image), detections_).ok()) continue;
      for (const auto& det : detections_) {
        const auto depth = clusterer_.estimate(vision::depth_view(image_.depth), det.box, &cameras_[k].camera());
        const auto fit = fitters_[k].fit(det, perception::cone_size(det.colour()),
                                         depth.status.ok() ? depth.depth_m : NAN);
        if (!fit.status.ok()) {
          ++stats_.failed_fits;
          continue;
        }
        measurements_.push_back({fit.position.head<2>(), fit.covariance.topLeftCorner<2, 2>(), det.colour(),
                                 static_cast<int>(k), 1});
      }
    }
    (void)dedup_.deduplicate(measurements_, unique_);  // bad fits are dropped and counted there
    d.cones.clear();
    ++stats_.frames;
    for (char v : in_view_) stats_.cones_in_view += v;
    for (const auto& m : unique_) {
      sim::DetectedCone out;
      out.position_m = m.position;
      out.covariance_m2 = m.covariance;
      out.color = m.colour;
      // Ground truth for the statistics and SLAM's association check.
      std::size_t best = scene_.size();
      double best_d = o_.match_radius_m;
      for (std::size_t j = 0; j < scene_.size(); ++j) {
        const double e = (scene_[j].base.head<2>() - m.position).norm();
        if (e < best_d) best_d = e, best = j;
      }
      if (best < scene_.size()) {
        out.true_index = static_cast<int>(scene_truth_[best]);
        ++stats_.cones_matched;
        stats_.position_error_m.push_back(best_d);
        const Eigen::Vector2d e = m.position - scene_[best].base.head<2>();
        stats_.nees.push_back(e.dot(out.covariance_m2.ldlt().solve(e)));
        if (m.colour != scene_[best].colour) ++stats_.colour_errors;
      } else {
        out.false_positive = true;
        ++stats_.false_cones;
      }
      ++stats_.cones_reported;
      d.cones.push_back(out);
    }
    stats_.frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }

  Inner& inner_;
  CameraPerceptionOptions o_;
  std::vector<sim::WorldCone> world_;
  Status construction_;  ///< why a camera or fitter could not be made
  std::vector<vision::SyntheticCamera> cameras_;
  std::vector<perception::ConeFitter> fitters_;
  vision::ColourConeDetector detector_;
  std::unique_ptr<vision::CenterNetDetector> net_;  ///< replaces detector_ when set
  Status net_status_;
  perception::DepthClusterer clusterer_;
  perception::ConeDeduplicator dedup_;
  TruthHistory truth_;
  sim::SensorFrame frame_;
  std::vector<vision::SceneCone> scene_;
  std::vector<std::size_t> scene_truth_;
  std::vector<char> in_view_;  ///< per scene cone: rendered by at least one camera
  vision::SyntheticFrame image_;
  std::vector<perception::Detection> detections_;
  std::vector<perception::ConeMeasurement> measurements_, unique_;
  CameraPerceptionStats stats_;
};

}  // namespace fsd::closed_loop
