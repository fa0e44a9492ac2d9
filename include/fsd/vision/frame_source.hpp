// SPDX-License-Identifier: MIT
#pragma once
// Camera frames for the perception pipeline: one interface, FrameSource, with OpenCV
// implementations for a live camera (V4L2 device or GStreamer pipeline), a video file
// and a directory of images (with their time stamps), plus an in-memory source and an
// image-directory writer (recording, and the synthetic camera's renders as a source).
//
// Every source hands out BGR images (CV_8UC3) with a time stamp in seconds and a
// sequence number (0, 1, 2, ... per source). End of stream and failures are Status
// codes, so a caller's loop is `while ((s = src.next(f)).ok()) ...; if (!end_of_stream(s)) report`.
#include <opencv2/core.hpp>

#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fsd/core/status.hpp"

namespace fsd::vision {

struct Frame {
  cv::Mat image;               ///< CV_8UC3, BGR
  double timestamp_s = 0.0;    ///< capture time [s] (clock: see the source)
  std::uint64_t sequence = 0;  ///< 0-based index of the frame in its source
};

/// The Status a source returns after its last frame (StatusCode::out_of_range).
Status end_of_stream_status(const std::string& source);
/// True for end_of_stream_status(): the stream ended normally, it is not an error.
bool end_of_stream(const Status& s) noexcept;

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Fills `frame` with the next frame (ok), or returns end_of_stream_status() after the
  /// last one, or the error that stopped the stream (the source stays at the error).
  virtual Status next(Frame& frame) = 0;
  /// What the source reads, for messages ("video file drive.avi").
  virtual std::string describe() const = 0;
  /// True when next() returns at once. Files and closed memory sources always are (next()
  /// decodes or reports the end); a source fed while it runs (a live camera behind a
  /// capture thread, a MemoryFrameSource still being pushed to) only once it holds a
  /// frame not yet handed out. A loop that must not block asks before next().
  virtual bool frame_ready() const { return true; }
};

// ---------------------------------------------------------------------------------------
// Live camera.

struct DeviceSourceOptions {
  /// A V4L2 device path ("/dev/video0") or index ("0"); ignored when `pipeline` is set.
  std::string device = "/dev/video0";
  /// A GStreamer pipeline ending in `appsink` (e.g. "v4l2src device=/dev/video0 !
  /// videoconvert ! appsink"); non-empty selects cv::CAP_GSTREAMER instead of V4L2.
  std::string pipeline;
  int width = 0, height = 0;  ///< requested image size [px]; 0 keeps the camera's
  double fps = 0.0;           ///< requested frame rate [Hz]; 0 keeps the camera's
  bool valid(std::string* why = nullptr) const;
};

/// A live camera through cv::VideoCapture. Time stamps are std::chrono::steady_clock
/// seconds taken when the frame is grabbed (the host's monotonic clock; latency inside
/// the camera and driver is not removed).
class DeviceFrameSource final : public FrameSource {
 public:
  /// unavailable when the device/pipeline cannot be opened (no camera, no GStreamer
  /// support in OpenCV), invalid_argument for impossible options.
  static Expected<std::unique_ptr<DeviceFrameSource>> open(const DeviceSourceOptions& options);
  Status next(Frame& frame) override;
  std::string describe() const override;
  ~DeviceFrameSource() override;

 private:
  struct Impl;
  explicit DeviceFrameSource(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------------
// Video file.

struct VideoFileOptions {
  /// Frame rate for the time stamps [Hz]; 0 takes the file's (CAP_PROP_FPS).
  double frame_rate_hz = 0.0;
  double start_time_s = 0.0;  ///< time stamp of the first frame
  bool valid(std::string* why = nullptr) const;
};

/// A video file (any container/codec OpenCV's backends read). Frame i is stamped
/// start_time_s + i / frame_rate (constant frame rate: the file's nominal rate).
class VideoFileSource final : public FrameSource {
 public:
  /// not_found for a missing file, parse_error when no backend can decode it or it
  /// reports no frame rate (set frame_rate_hz then), invalid_argument for bad options.
  static Expected<std::unique_ptr<VideoFileSource>> open(const std::filesystem::path& path,
                                                         const VideoFileOptions& options = {});
  Status next(Frame& frame) override;
  std::string describe() const override;
  double frame_rate_hz() const noexcept { return rate_hz_; }
  ~VideoFileSource() override;

 private:
  struct Impl;
  VideoFileSource(std::unique_ptr<Impl> impl, std::filesystem::path path, double rate_hz, double t0);
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
  double rate_hz_, t0_;
  std::uint64_t index_ = 0;
  bool failed_ = false;
};

// ---------------------------------------------------------------------------------------
// Image directory.

/// File name of the optional time-stamp table beside the images.
inline constexpr const char* kTimestampsFile = "timestamps.csv";

struct ImageDirectoryOptions {
  /// Used when the directory has no timestamps.csv: frame i is stamped
  /// start_time_s + i / frame_rate_hz. 0 = none (then timestamps.csv is required).
  double frame_rate_hz = 0.0;
  double start_time_s = 0.0;
  bool valid(std::string* why = nullptr) const;
};

/// The images of a directory (.png .jpg .jpeg .bmp .tif .tiff .ppm .pgm, any case) in
/// file-name order. Time stamps come from `timestamps.csv` in the same directory —
/// lines `file_name,timestamp_s` (an optional `file...` header line, `#` comments and
/// blank lines are skipped), one per image — else from ImageDirectoryOptions. Images are
/// decoded lazily in next(); grey images are converted to BGR.
class ImageDirectorySource final : public FrameSource {
 public:
  /// not_found: missing directory, no images, an image without a time stamp;
  /// parse_error: a malformed timestamps.csv line or one naming a missing image
  /// (file:line); out_of_order: time stamps not strictly increasing in file-name order
  /// (naming the offending line); invalid_argument: no timestamps.csv and no frame rate.
  static Expected<std::unique_ptr<ImageDirectorySource>> open(const std::filesystem::path& dir,
                                                              const ImageDirectoryOptions& options = {});
  /// parse_error naming the file for an image OpenCV cannot decode.
  Status next(Frame& frame) override;
  std::string describe() const override;
  std::size_t size() const noexcept { return files_.size(); }
  const std::vector<std::filesystem::path>& files() const noexcept { return files_; }
  const std::vector<double>& timestamps() const noexcept { return timestamps_; }

 private:
  ImageDirectorySource(std::filesystem::path dir, std::vector<std::filesystem::path> files,
                       std::vector<double> timestamps)
      : dir_(std::move(dir)), files_(std::move(files)), timestamps_(std::move(timestamps)) {}
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> files_;
  std::vector<double> timestamps_;
  std::size_t index_ = 0;
  bool failed_ = false;
};

/// Writes frames as `frame_000000.png`, ... plus timestamps.csv, the layout
/// ImageDirectorySource reads back (lossless, so a replay sees the same pixels).
/// Use it to record a camera or to turn SyntheticCamera renders into a source.
class ImageDirectoryWriter {
 public:
  /// Creates the directory if needed; a directory that already holds a timestamps.csv
  /// is refused (invalid_argument) rather than mixed with a new recording.
  static Expected<ImageDirectoryWriter> create(const std::filesystem::path& dir);
  /// invalid_argument for an empty/non-8-bit image or a time stamp not after the
  /// previous one; unavailable when the file cannot be written.
  Status write(const cv::Mat& image, double timestamp_s);
  std::size_t frames_written() const noexcept { return count_; }
  /// The time stamp as timestamps.csv stores it (9 decimals), i.e. what a reader gets
  /// back: a recorder that must repeat bit for bit uses this value itself.
  static double stored_timestamp(double timestamp_s);

 private:
  explicit ImageDirectoryWriter(std::filesystem::path dir) : dir_(std::move(dir)) {}
  std::filesystem::path dir_;
  std::size_t count_ = 0;
  double last_t_ = 0.0;
};

/// Frames held in memory (tests, simulation): handed out in order, renumbered 0..n-1;
/// time stamps must increase strictly (checked -> status(), which then sticks). Given at
/// construction, the source is closed: after the last frame comes the end of stream.
/// Default-constructed it is open: a simulation push()es frames as it renders them,
/// frame_ready() says whether one is waiting, and close() ends the stream. A frame is
/// released when handed out (a long simulation holds only the frames not yet read); the
/// caller gets the pixel buffer it gave (cv::Mat semantics: clone a buffer you reuse).
class MemoryFrameSource final : public FrameSource {
 public:
  MemoryFrameSource() = default;
  explicit MemoryFrameSource(std::vector<Frame> frames);
  Status status() const { return status_; }
  /// Appends a frame to an open source; out_of_order for a time stamp not after the
  /// previous frame's (or not finite), invalid_argument after close().
  Status push(Frame frame);
  void close() noexcept { closed_ = true; }
  /// unavailable when the source is open and has no frame waiting (ask frame_ready()).
  Status next(Frame& frame) override;
  bool frame_ready() const override { return !status_.ok() || !frames_.empty() || closed_; }
  std::string describe() const override { return "memory frames"; }

 private:
  std::deque<Frame> frames_;  ///< pushed, not yet handed out
  std::uint64_t pushed_ = 0;
  double last_t_ = 0.0;
  Status status_;
  bool closed_ = false;
};

// ---------------------------------------------------------------------------------------

/// The configured source, by type: what apps/fsd-car's camera section selects.
enum class FrameSourceType : std::uint8_t { device, video, images };

struct FrameSourceConfig {
  FrameSourceType type = FrameSourceType::device;
  std::string path;  ///< device path or index, video file, or image directory
  std::string pipeline;  ///< device: GStreamer pipeline (overrides path)
  int width = 0, height = 0;   ///< device: requested size [px], 0 = camera's
  double frame_rate_hz = 0.0;  ///< device: requested rate; video/images: time-stamp rate (0 = file's / timestamps.csv)
  double start_time_s = 0.0;   ///< video/images: time stamp of the first frame
};

/// Opens the source a FrameSourceConfig describes.
Expected<std::unique_ptr<FrameSource>> open_frame_source(const FrameSourceConfig& config);

}  // namespace fsd::vision
