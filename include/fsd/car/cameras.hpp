// SPDX-License-Identifier: MIT
#pragma once
// The car's cameras in its loop: each camera's frame source, the cone detector (colour
// segmentation or the CenterNet net), the ConeFitter and the deduplicator over the
// cameras whose frames were captured together, giving the ConeFrameRecords CarLoop takes.
//
// A frame source has images only, no stereo depth, so every fit is mono: the keypoints
// plus the ground constraint (the cone stands on z = 0 of the vehicle frame).
//
// Single-threaded, driven by the loop's clock: poll(t) processes, in capture order, the
// frames captured up to t and hands out the cone frames that have arrived by t (arrival
// = capture + the measured detect/fit/dedup time, or a fixed latency). That is exact for
// recorded sources (image directories, video files) replayed against a candump log. A
// source fed while it runs (a live camera behind its capture thread, the simulator's
// renders) is only read once frame_ready(): poll() never blocks, and it waits for a
// camera without a frame until the sync window of the group's earliest frame has passed.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fsd/car/car_loop.hpp"
#include "fsd/perception/camera_model.hpp"
#include "fsd/perception/cone_fitter.hpp"
#include "fsd/perception/dedup.hpp"
#include "fsd/vision/centernet_detector.hpp"
#include "fsd/vision/colour_detector.hpp"
#include "fsd/vision/frame_source.hpp"

namespace fsd::car {

struct CarCamera {
  std::string name = "camera";
  std::unique_ptr<vision::FrameSource> source;
  perception::PinholeCamera camera;  ///< intrinsics and mount in the vehicle frame
};

struct CarPerceptionOptions {
  std::string centernet_model;  ///< ONNX file; empty selects the colour detector
  vision::ColourDetectorOptions colour_detector;
  vision::CenterNetDetectorOptions centernet;
  perception::ConeFitterOptions cone_fitter;
  double keypoint_sigma_px = 2.0;  ///< the fitter's keypoint noise (both cone sizes)
  perception::DedupOptions dedup;
  double camera_sync_s = 0.005;  ///< frames within this of the group's earliest are one cone frame
  /// Arrival = capture + this; < 0: capture + the measured processing time. Measured
  /// times vary run to run, so a replay that must repeat itself uses a fixed value.
  double processing_latency_s = -1.0;
};

struct CarCameraCounts {
  long frames = 0;       ///< images processed, all cameras
  long cone_frames = 0;  ///< groups of frames (one capture) made into cone frames
  long detections = 0, failed_fits = 0, cones = 0;  ///< cones: after dedup
  double max_processing_ms = 0.0;
};

/// The rig fsd-sim --record renders with camera perception on and fsd-car --replay
/// reads back: the paper's two near cameras, "left" at +yaw_rad and "right" at -yaw_rad,
/// at `image_scale` of 1920x1200 (perception::paper_near_camera); their frames are the
/// image directories DIR/cameras/left and DIR/cameras/right.
struct RecordedCamera {
  std::string name;
  perception::PinholeCamera camera;
};
std::vector<RecordedCamera> recorded_camera_rig(double image_scale, double yaw_rad);
/// The perception both sides run on that rig: the colour detector, or the trained net in
/// `centernet_model` (an ONNX file, with vision::cone_net_options()) when it is not empty;
/// the default fitter and deduplicator; and a fixed latency, so that the replay hands each
/// cone frame to the same tick.
CarPerceptionOptions recorded_perception_options(double processing_latency_s, const std::string& centernet_model = {});

class CarCameras {
 public:
  /// invalid_argument for no cameras, a missing source, bad options or an
  /// invalid camera model (naming the camera); the net's load errors (not_found, parse_error).
  static Expected<CarCameras> create(std::vector<CarCamera> cameras, const CarPerceptionOptions& options);

  /// Processes every frame captured at or before t_ns (loop clock) and appends the cone
  /// frames that arrived by then, in arrival order. Errors name the camera: a source
  /// failing, an image whose size differs from the camera's intrinsics, the detector.
  Status poll(std::int64_t t_ns, std::vector<ConeFrameRecord>& out);
  /// The cone detector in use: "CenterNet" (the trained net) or "colour".
  const char* detector_name() const noexcept { return net_ ? "CenterNet" : "colour"; }
  /// Every source ended and every cone frame was handed out.
  bool done() const noexcept;
  const CarCameraCounts& counts() const noexcept { return counts_; }
  std::size_t size() const noexcept { return slots_.size(); }

 private:
  struct Slot {
    CarCamera camera;
    perception::ConeFitter fitter;
    vision::Frame frame;
    bool have = false, ended = false;
  };
  CarCameras() = default;
  Status process_group(double t0_s);

  std::vector<Slot> slots_;
  double sync_s_ = 0.0;
  double fixed_latency_s_ = -1.0;
  vision::ColourConeDetector colour_;
  std::unique_ptr<vision::CenterNetDetector> net_;  ///< replaces colour_ when set
  perception::ConeDeduplicator dedup_;
  std::vector<perception::Detection> detections_;
  std::vector<perception::ConeMeasurement> measurements_, unique_;
  std::vector<ConeFrameRecord> ready_;  ///< processed, not yet arrived
  CarCameraCounts counts_;
};

}  // namespace fsd::car
