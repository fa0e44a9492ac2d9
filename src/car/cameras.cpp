// SPDX-License-Identifier: MIT
#include "fsd/car/cameras.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fsd/perception/cone_model.hpp"
#include "fsd/perception/keypoint_noise.hpp"
#include "fsd/perception/reference_cameras.hpp"
#include "fsd/vision/opencv_views.hpp"

namespace fsd::car {

namespace {

Status camera_error(StatusCode code, const std::string& camera, const std::string& what) {
  return Status(code, "camera '" + camera + "': " + what);
}

std::int64_t seconds_to_us_ns(double s) { return std::llround(s * 1e6) * 1000; }

}  // namespace

std::vector<RecordedCamera> recorded_camera_rig(double image_scale, double yaw_rad) {
  return {{"left", perception::paper_near_camera(yaw_rad, image_scale)},
          {"right", perception::paper_near_camera(-yaw_rad, image_scale)}};
}

CarPerceptionOptions recorded_perception_options(double processing_latency_s, const std::string& centernet_model) {
  CarPerceptionOptions o;
  o.processing_latency_s = processing_latency_s;
  if (!centernet_model.empty()) {
    o.centernet_model = centernet_model;
    o.centernet = vision::cone_net_options();
  }
  return o;
}

Expected<CarCameras> CarCameras::create(std::vector<CarCamera> cameras, const CarPerceptionOptions& o) {
  if (cameras.empty()) return Status(StatusCode::invalid_argument, "no cameras");
  std::string why;
  if (!o.cone_fitter.valid(&why)) return Status(StatusCode::invalid_argument, "cone_fitter: " + why);
  if (!o.dedup.valid(&why)) return Status(StatusCode::invalid_argument, "dedup: " + why);
  if (!o.colour_detector.valid(&why)) return Status(StatusCode::invalid_argument, "colour_detector: " + why);
  if (!(std::isfinite(o.keypoint_sigma_px) && o.keypoint_sigma_px > 0.0))
    return Status(StatusCode::invalid_argument, "keypoint_sigma_px must be finite and > 0");
  if (!(std::isfinite(o.camera_sync_s) && o.camera_sync_s >= 0.0))
    return Status(StatusCode::invalid_argument, "camera_sync_s must be finite and >= 0");
  if (!std::isfinite(o.processing_latency_s))
    return Status(StatusCode::invalid_argument, "processing_latency_s must be finite (< 0: measured)");
  CarCameras c;
  c.sync_s_ = o.camera_sync_s;
  c.fixed_latency_s_ = o.processing_latency_s;
  auto colour = vision::ColourConeDetector::create(o.colour_detector);
  if (!colour) return colour.error();
  c.colour_ = std::move(*colour);
  auto dedup = perception::ConeDeduplicator::create(o.dedup);
  if (!dedup) return dedup.error();
  c.dedup_ = std::move(*dedup);
  if (!o.centernet_model.empty()) {
    auto net = vision::CenterNetDetector::load(o.centernet_model, o.centernet);
    if (!net) return net.error();
    c.net_ = std::move(*net);
  }
  const perception::KeypointNoise noise(o.keypoint_sigma_px);
  c.slots_.reserve(cameras.size());
  for (CarCamera& cam : cameras) {
    if (!cam.source) return camera_error(StatusCode::invalid_argument, cam.name, "no frame source");
    if (!cam.camera.valid(&why)) return camera_error(StatusCode::invalid_argument, cam.name, why);
    auto fitter = perception::ConeFitter::create(cam.camera, o.cone_fitter, noise, noise);
    if (!fitter) return camera_error(StatusCode::invalid_argument, cam.name, fitter.error().message());
    c.slots_.push_back(Slot{std::move(cam), std::move(*fitter), {}, false, false});
  }
  // The first detect() of a detector allocates its buffers (the net: initialises cv::dnn),
  // ~0.2 s: done now, so the first frame's arrival is not late by it.
  const auto& K = c.slots_.front().camera.camera.intrinsics;
  const cv::Mat blank(K.height, K.width, CV_8UC3, cv::Scalar::all(0));
  perception::ConeDetector& detector = c.net_ ? static_cast<perception::ConeDetector&>(*c.net_) : c.colour_;
  if (Status s = detector.detect(vision::image_view(blank), c.detections_); !s.ok()) return s;
  c.detections_.clear();
  return c;
}

bool CarCameras::done() const noexcept {
  for (const Slot& s : slots_)
    if (!s.ended || s.have) return false;
  return ready_.empty();
}

Status CarCameras::poll(std::int64_t t_ns, std::vector<ConeFrameRecord>& out) {
  const double t = static_cast<double>(t_ns) * 1e-9;
  while (true) {
    // Look one frame ahead in every source: the group is decided by the earliest stamp.
    bool waiting = false;  // a source fed while it runs has no frame yet
    for (Slot& s : slots_) {
      if (s.have || s.ended) continue;
      if (!s.camera.source->frame_ready()) {
        waiting = true;
        continue;
      }
      const Status st = s.camera.source->next(s.frame);
      if (st.ok()) s.have = true;
      else if (vision::end_of_stream(st)) s.ended = true;
      else return camera_error(st.code(), s.camera.name, st.message());
    }
    double t0 = INFINITY;
    for (const Slot& s : slots_)
      if (s.have) t0 = std::min(t0, s.frame.timestamp_s);
    if (!(t0 <= t)) break;
    // The waiting camera may still deliver a frame of this capture: not before the sync window has passed.
    if (waiting && t < t0 + sync_s_) break;
    if (Status st = process_group(t0); !st.ok()) return st;
  }
  // Processing times differ, so arrival order can differ from capture order.
  std::stable_sort(ready_.begin(), ready_.end(), [](const auto& a, const auto& b) { return a.arrival_ns < b.arrival_ns; });
  std::size_t n = 0;
  while (n < ready_.size() && ready_[n].arrival_ns <= t_ns) ++n;
  for (std::size_t i = 0; i < n; ++i) out.push_back(std::move(ready_[i]));
  ready_.erase(ready_.begin(), ready_.begin() + static_cast<std::ptrdiff_t>(n));
  return Status();
}

Status CarCameras::process_group(double t0_s) {
  const auto start = std::chrono::steady_clock::now();
  measurements_.clear();
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    Slot& s = slots_[k];
    if (!s.have || s.frame.timestamp_s > t0_s + sync_s_) continue;
    s.have = false;
    ++counts_.frames;
    const auto& K = s.camera.camera.intrinsics;
    if (s.frame.image.cols != K.width || s.frame.image.rows != K.height)
      return camera_error(StatusCode::invalid_argument, s.camera.name,
                          "frame " + std::to_string(s.frame.sequence) + " is " + std::to_string(s.frame.image.cols) + "x" +
                              std::to_string(s.frame.image.rows) + " px, the intrinsics say " + std::to_string(K.width) +
                              "x" + std::to_string(K.height));
    detections_.clear();
    perception::ConeDetector& detector = net_ ? static_cast<perception::ConeDetector&>(*net_) : colour_;
    if (Status st = detector.detect(vision::image_view(s.frame.image), detections_); !st.ok())
      return camera_error(st.code(), s.camera.name, "frame " + std::to_string(s.frame.sequence) + ": " + st.message());
    counts_.detections += static_cast<long>(detections_.size());
    for (const auto& det : detections_) {
      const auto fit = s.fitter.fit(det, perception::cone_size(det.colour()));  // mono: no depth
      if (!fit.status.ok()) {
        ++counts_.failed_fits;
        continue;
      }
      measurements_.push_back({fit.position.head<2>(), fit.covariance.topLeftCorner<2, 2>(), det.colour(),
                               static_cast<int>(k), 1});
    }
  }
  (void)dedup_.deduplicate(measurements_, unique_);  // drops (and counts) unusable fits
  ConeFrameRecord r;
  r.capture_s = t0_s;
  r.cones.reserve(unique_.size());
  for (const auto& m : unique_) {
    slam::ConeObservation c;
    c.position_m = m.position;
    c.covariance_m2 = m.covariance;
    c.color = m.colour;
    r.cones.push_back(c);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  counts_.max_processing_ms = std::max(counts_.max_processing_ms, ms);
  r.arrival_ns = seconds_to_us_ns(t0_s + (fixed_latency_s_ >= 0.0 ? fixed_latency_s_ : ms * 1e-3));
  ++counts_.cone_frames;
  counts_.cones += static_cast<long>(r.cones.size());
  ready_.push_back(std::move(r));
  return Status();
}

}  // namespace fsd::car
