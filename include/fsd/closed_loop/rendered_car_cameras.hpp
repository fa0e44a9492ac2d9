// SPDX-License-Identifier: MIT
#pragma once
// The car's cameras in the simulator (fsd-sim --driver stack --perception camera): the
// recorded rig (car::recorded_camera_rig) renders the true cones where the car was when
// each cone frame was captured, and the car's own pipeline (car::CarCameras: colour
// detector, mono ConeFitter, dedup, fixed latency) turns the images into cone frames.
// It is the pipeline fsd-car runs, so with a record directory, where every frame is also
// written losslessly (DIR/cameras/<name>/frame_*.png + timestamps.csv), fsd-car --replay
// gives the stack the very same cones and so the same commands.
//
// The simulator's cone detector still sets the schedule (capture times, 20 Hz); its cone
// lists are not used.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fsd/closed_loop/camera_scene.hpp"
#include "fsd/car/cameras.hpp"
#include "fsd/vision/frame_source.hpp"
#include "fsd/vision/synthetic_camera.hpp"

namespace fsd::closed_loop {

struct RenderedCarCameraOptions {
  double image_scale = 0.5;                ///< of 1920x1200 (960x600: a 20 m cone is ~11 px tall)
  double yaw_rad = 27.5 * M_PI / 180.0;    ///< the two cameras look ±yaw (125° together)
  double max_range_m = 18.0;               ///< farther cones are not rendered (as camera_perception_driver.hpp)
  /// Capture -> cone frame, fixed. Must not be shorter than the simulator's cone latency
  /// (the frame is rendered when the simulator delivers it); checked per frame.
  double latency_s = 0.051;
  std::uint32_t seed = 1;                  ///< image noise
  /// The trained net (an ONNX file run through cv::dnn with vision::cone_net_options())
  /// as the cone detector; empty: the colour detector.
  std::string centernet_model;
};

class RenderedCarCameras {
 public:
  /// `record_dir` empty: nothing is written. Errors: bad options, an unwritable directory,
  /// CarCameras' own (camera models, detector).
  static Expected<RenderedCarCameras> create(const Track& track, const RenderedCarCameraOptions& o,
                                             const std::filesystem::path& record_dir) {
    if (!(o.image_scale > 0.0 && o.image_scale <= 1.0))
      return Status(StatusCode::invalid_argument, "camera image scale must be in (0, 1]");
    if (!(std::isfinite(o.latency_s) && o.latency_s >= 0.0))
      return Status(StatusCode::invalid_argument, "camera latency must be finite and >= 0");
    RenderedCarCameras r;
    r.o_ = o;
    r.world_ = sim::world_cones(track);
    std::vector<car::CarCamera> cams;
    std::uint32_t k = 0;
    for (const auto& rc : car::recorded_camera_rig(o.image_scale, o.yaw_rad)) {
      vision::SyntheticCameraOptions so;
      so.render_depth = false;  // the car's cameras are mono
      so.seed = o.seed * 2u + k++;
      auto renderer = vision::SyntheticCamera::create(rc.camera, so);
      if (!renderer) return renderer.error();
      Lens lens{std::move(*renderer), nullptr, std::nullopt};
      auto source = std::make_unique<vision::MemoryFrameSource>();
      lens.source = source.get();  // owned by the CarCameras slot; the address stays
      if (!record_dir.empty()) {
        auto w = vision::ImageDirectoryWriter::create(record_dir / "cameras" / rc.name);
        if (!w) return w.error();
        lens.writer = std::move(*w);
      }
      r.lenses_.push_back(std::move(lens));
      cams.push_back({rc.name, std::move(source), rc.camera});
    }
    auto cc = car::CarCameras::create(std::move(cams), car::recorded_perception_options(o.latency_s, o.centernet_model));
    if (!cc) return cc.error();
    r.cameras_.emplace(std::move(*cc));
    return r;
  }

  /// Renders, writes and queues both cameras' frames of a capture at t_s on the loop's
  /// clock, the car at `pose` (world frame). The stamp is the one the files keep.
  Status capture(double t_s, const Pose2d& pose) {
    const double t = vision::ImageDirectoryWriter::stored_timestamp(t_s);
    cones_around(world_, pose, o_.max_range_m, scene_);
    for (Lens& l : lenses_) {
      if (Status s = l.renderer.render(scene_, frame_); !s.ok()) return s;
      if (l.writer)
        if (Status s = l.writer->write(frame_.image, t); !s.ok()) return s;
      vision::Frame f;
      f.image = frame_.image.clone();  // the renderer reuses frame_
      f.timestamp_s = t;
      if (Status s = l.source->push(std::move(f)); !s.ok()) return s;
    }
    return Status::ok_status();
  }

  /// The cone frames that arrive by t_ns (car::CarCameras::poll).
  Status poll(std::int64_t t_ns, std::vector<car::ConeFrameRecord>& out) { return cameras_->poll(t_ns, out); }
  const car::CarCameraCounts& counts() const noexcept { return cameras_->counts(); }
  const char* detector_name() const noexcept { return cameras_->detector_name(); }
  const RenderedCarCameraOptions& options() const noexcept { return o_; }

 private:
  struct Lens {
    vision::SyntheticCamera renderer;
    vision::MemoryFrameSource* source;
    std::optional<vision::ImageDirectoryWriter> writer;
  };
  RenderedCarCameras() = default;

  RenderedCarCameraOptions o_;
  std::vector<sim::WorldCone> world_;
  std::vector<Lens> lenses_;
  std::optional<car::CarCameras> cameras_;
  std::vector<vision::SceneCone> scene_;
  vision::SyntheticFrame frame_;
};

}  // namespace fsd::closed_loop
