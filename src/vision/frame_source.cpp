// SPDX-License-Identifier: MIT
#include "fsd/vision/frame_source.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <system_error>

namespace fsd::vision {
namespace fs = std::filesystem;

Status end_of_stream_status(const std::string& source) {
  return Status(StatusCode::out_of_range, "end of stream: " + source);
}
bool end_of_stream(const Status& s) noexcept { return s.code() == StatusCode::out_of_range; }

namespace {

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

/// Brings a decoded image to CV_8UC3 BGR (grey and BGRA inputs are converted).
Status to_bgr(const cv::Mat& in, cv::Mat& out, const std::string& what) {
  if (in.empty()) return Status(StatusCode::parse_error, what + ": empty image");
  if (in.depth() != CV_8U) return Status(StatusCode::parse_error, what + ": not an 8-bit image");
  switch (in.channels()) {
    case 3: out = in; return Status::ok_status();
    case 1: cv::cvtColor(in, out, cv::COLOR_GRAY2BGR); return Status::ok_status();
    case 4: cv::cvtColor(in, out, cv::COLOR_BGRA2BGR); return Status::ok_status();
    default: return Status(StatusCode::parse_error, what + ": unsupported channel count");
  }
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_image_file(const fs::path& p) {
  static const char* kExt[] = {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm"};
  const std::string e = lower(p.extension().string());
  return std::any_of(std::begin(kExt), std::end(kExt), [&](const char* k) { return e == k; });
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool parse_double(std::string_view s, double& v) {
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(v);
}

}  // namespace

// ---------------------------------------------------------------------------------------
// DeviceFrameSource

bool DeviceSourceOptions::valid(std::string* why) const {
  const auto fail = [&](const char* m) { if (why) *why = m; return false; };
  if (pipeline.empty() && device.empty()) return fail("need a device path/index or a GStreamer pipeline");
  if (width < 0 || height < 0) return fail("width and height must be >= 0 (0 = camera's)");
  if (!finite_nonneg(fps)) return fail("fps must be finite and >= 0 (0 = camera's)");
  return true;
}

struct DeviceFrameSource::Impl {
  cv::VideoCapture capture;
  std::string name;
  std::uint64_t index = 0;
  cv::Mat raw;
};

DeviceFrameSource::DeviceFrameSource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DeviceFrameSource::~DeviceFrameSource() = default;

Expected<std::unique_ptr<DeviceFrameSource>> DeviceFrameSource::open(const DeviceSourceOptions& o) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, "camera device: " + why);
  auto impl = std::make_unique<Impl>();
  bool opened = false;
  if (!o.pipeline.empty()) {
    impl->name = "GStreamer pipeline '" + o.pipeline + "'";
    opened = impl->capture.open(o.pipeline, cv::CAP_GSTREAMER);
  } else {
    impl->name = "camera device " + o.device;
    int index = -1;
    const auto r = std::from_chars(o.device.data(), o.device.data() + o.device.size(), index);
    const bool numeric = r.ec == std::errc() && r.ptr == o.device.data() + o.device.size();
    if (!numeric && !fs::exists(o.device))
      return Status(StatusCode::unavailable, impl->name + ": no such device");
    opened = numeric ? impl->capture.open(index, cv::CAP_V4L2) : impl->capture.open(o.device, cv::CAP_V4L2);
  }
  if (!opened || !impl->capture.isOpened())
    return Status(StatusCode::unavailable, impl->name + ": cannot be opened (no camera, busy, or the "
                                                        "OpenCV build lacks this backend)");
  if (o.width > 0) impl->capture.set(cv::CAP_PROP_FRAME_WIDTH, o.width);
  if (o.height > 0) impl->capture.set(cv::CAP_PROP_FRAME_HEIGHT, o.height);
  if (o.fps > 0.0) impl->capture.set(cv::CAP_PROP_FPS, o.fps);
  return std::unique_ptr<DeviceFrameSource>(new DeviceFrameSource(std::move(impl)));
}

Status DeviceFrameSource::next(Frame& frame) {
  if (!impl_->capture.grab()) return Status(StatusCode::unavailable, impl_->name + ": grab failed (camera lost?)");
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (!impl_->capture.retrieve(impl_->raw))
    return Status(StatusCode::unavailable, impl_->name + ": retrieve failed");
  if (Status s = to_bgr(impl_->raw, frame.image, impl_->name); !s.ok()) return s;
  frame.timestamp_s = t;
  frame.sequence = impl_->index++;
  return Status::ok_status();
}

std::string DeviceFrameSource::describe() const { return impl_->name; }

// ---------------------------------------------------------------------------------------
// VideoFileSource

bool VideoFileOptions::valid(std::string* why) const {
  const auto fail = [&](const char* m) { if (why) *why = m; return false; };
  if (!finite_nonneg(frame_rate_hz)) return fail("frame_rate_hz must be finite and >= 0 (0 = the file's)");
  if (!std::isfinite(start_time_s)) return fail("start_time_s must be finite");
  return true;
}

struct VideoFileSource::Impl {
  cv::VideoCapture capture;
  cv::Mat raw;
};

VideoFileSource::VideoFileSource(std::unique_ptr<Impl> impl, fs::path path, double rate_hz, double t0)
    : impl_(std::move(impl)), path_(std::move(path)), rate_hz_(rate_hz), t0_(t0) {}
VideoFileSource::~VideoFileSource() = default;

Expected<std::unique_ptr<VideoFileSource>> VideoFileSource::open(const fs::path& path, const VideoFileOptions& o) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, path.string() + ": " + why);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status(StatusCode::not_found, path.string() + ": no such video file");
  auto impl = std::make_unique<Impl>();
  // FFmpeg reads the common containers; OpenCV's own MJPEG reader is the fallback. Not
  // CAP_ANY: it would also try GStreamer, whose plugin scan on an undecodable file leaks
  // inside libusb (LeakSanitizer fails the ASan run) and floods stderr.
  bool opened = false;
  for (int api : {cv::CAP_FFMPEG, cv::CAP_OPENCV_MJPEG})
    if (!opened) opened = impl->capture.open(path.string(), api) && impl->capture.isOpened();
  if (!opened)
    return Status(StatusCode::parse_error, path.string() + ": no OpenCV video backend can decode this file");
  double rate = o.frame_rate_hz;
  if (rate <= 0.0) {
    rate = impl->capture.get(cv::CAP_PROP_FPS);
    if (!(std::isfinite(rate) && rate > 0.0))
      return Status(StatusCode::parse_error, path.string() + ": the file reports no frame rate; set frame_rate_hz");
  }
  return std::unique_ptr<VideoFileSource>(new VideoFileSource(std::move(impl), path, rate, o.start_time_s));
}

Status VideoFileSource::next(Frame& frame) {
  if (failed_) return Status(StatusCode::parse_error, path_.string() + ": stream stopped at an earlier error");
  if (!impl_->capture.read(impl_->raw) || impl_->raw.empty()) return end_of_stream_status(describe());
  if (Status s = to_bgr(impl_->raw, frame.image, path_.string() + " frame " + std::to_string(index_)); !s.ok()) {
    failed_ = true;
    return s;
  }
  frame.timestamp_s = t0_ + static_cast<double>(index_) / rate_hz_;
  frame.sequence = index_++;
  return Status::ok_status();
}

std::string VideoFileSource::describe() const { return "video file " + path_.string(); }

// ---------------------------------------------------------------------------------------
// ImageDirectorySource

bool ImageDirectoryOptions::valid(std::string* why) const {
  const auto fail = [&](const char* m) { if (why) *why = m; return false; };
  if (!finite_nonneg(frame_rate_hz)) return fail("frame_rate_hz must be finite and >= 0 (0 = timestamps.csv)");
  if (!std::isfinite(start_time_s)) return fail("start_time_s must be finite");
  return true;
}

Expected<std::unique_ptr<ImageDirectorySource>> ImageDirectorySource::open(const fs::path& dir,
                                                                           const ImageDirectoryOptions& o) {
  std::string why;
  if (!o.valid(&why)) return Status(StatusCode::invalid_argument, dir.string() + ": " + why);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status(StatusCode::not_found, dir.string() + ": no such image directory");
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec) && is_image_file(e.path())) files.push_back(e.path());
  if (ec) return Status(StatusCode::unavailable, dir.string() + ": cannot list: " + ec.message());
  if (files.empty()) return Status(StatusCode::not_found, dir.string() + ": no images in the directory");
  // Sorted by file name (byte order): zero-padded frame numbers come out in order.
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename().string() < b.filename().string(); });

  std::vector<double> stamps(files.size());
  const fs::path table = dir / kTimestampsFile;
  if (fs::exists(table, ec)) {
    std::ifstream in(table);
    if (!in) return Status(StatusCode::unavailable, table.string() + ": cannot open");
    std::map<std::string, std::pair<double, int>> by_name;  // file name -> (time, line)
    std::string line;
    int no = 0;
    const auto err = [&](StatusCode c, const std::string& m) {
      return Status(c, table.string() + ":" + std::to_string(no) + ": " + m);
    };
    while (std::getline(in, line)) {
      ++no;
      const std::string_view l = trim(line);
      if (l.empty() || l.front() == '#') continue;
      const std::size_t comma = l.find(',');
      if (comma == std::string_view::npos) return err(StatusCode::parse_error, "expected 'file_name,timestamp_s'");
      const std::string name(trim(l.substr(0, comma)));
      const std::string_view value = trim(l.substr(comma + 1));
      double t = 0.0;
      if (!parse_double(value, t)) {
        if (by_name.empty() && lower(name).starts_with("file")) continue;  // header line
        return err(StatusCode::parse_error, "malformed time stamp '" + std::string(value) + "'");
      }
      if (!fs::exists(dir / name, ec)) return err(StatusCode::parse_error, "no image '" + name + "' in the directory");
      if (!by_name.emplace(name, std::make_pair(t, no)).second)
        return err(StatusCode::parse_error, "second time stamp for '" + name + "'");
    }
    int previous_line = 0;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const std::string name = files[i].filename().string();
      const auto it = by_name.find(name);
      if (it == by_name.end())
        return Status(StatusCode::not_found, table.string() + ": no time stamp for image '" + name + "'");
      stamps[i] = it->second.first;
      if (i > 0 && !(stamps[i] > stamps[i - 1])) {
        no = it->second.second;
        return err(StatusCode::out_of_order,
                   "time stamp of '" + name + "' is not after the previous image's (line " +
                       std::to_string(previous_line) + ")");
      }
      previous_line = it->second.second;
    }
  } else {
    if (!(o.frame_rate_hz > 0.0))
      return Status(StatusCode::invalid_argument,
                    dir.string() + ": no timestamps.csv in the directory and no frame_rate_hz set");
    for (std::size_t i = 0; i < files.size(); ++i)
      stamps[i] = o.start_time_s + static_cast<double>(i) / o.frame_rate_hz;
  }
  return std::unique_ptr<ImageDirectorySource>(new ImageDirectorySource(dir, std::move(files), std::move(stamps)));
}

Status ImageDirectorySource::next(Frame& frame) {
  if (failed_) return Status(StatusCode::parse_error, dir_.string() + ": stream stopped at an earlier error");
  if (index_ >= files_.size()) return end_of_stream_status(describe());
  const fs::path& file = files_[index_];
  const cv::Mat raw = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) {
    failed_ = true;
    return Status(StatusCode::parse_error, file.string() + ": cannot decode the image");
  }
  if (Status s = to_bgr(raw, frame.image, file.string()); !s.ok()) {
    failed_ = true;
    return s;
  }
  frame.timestamp_s = timestamps_[index_];
  frame.sequence = index_++;
  return Status::ok_status();
}

std::string ImageDirectorySource::describe() const { return "image directory " + dir_.string(); }

// ---------------------------------------------------------------------------------------
// ImageDirectoryWriter

Expected<ImageDirectoryWriter> ImageDirectoryWriter::create(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) return Status(StatusCode::unavailable, dir.string() + ": cannot create the directory");
  if (fs::exists(dir / kTimestampsFile, ec))
    return Status(StatusCode::invalid_argument, dir.string() + ": already holds a recording (timestamps.csv)");
  std::ofstream out(dir / kTimestampsFile);
  out << "file,timestamp_s\n";
  if (!out) return Status(StatusCode::unavailable, (dir / kTimestampsFile).string() + ": cannot write");
  return ImageDirectoryWriter(dir);
}

double ImageDirectoryWriter::stored_timestamp(double timestamp_s) {
  char text[64];
  const int n = std::snprintf(text, sizeof text, "%.9f", timestamp_s);
  double back = timestamp_s;
  std::from_chars(text, text + n, back);  // as the reader parses timestamps.csv
  return back;
}

Status ImageDirectoryWriter::write(const cv::Mat& image, double timestamp_s) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    return Status(StatusCode::invalid_argument, "ImageDirectoryWriter: need an 8-bit grey or BGR image");
  if (!std::isfinite(timestamp_s) || (count_ > 0 && !(timestamp_s > last_t_)))
    return Status(StatusCode::invalid_argument, "ImageDirectoryWriter: time stamps must be finite and increasing");
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06zu.png", count_);
  if (!cv::imwrite((dir_ / name).string(), image))
    return Status(StatusCode::unavailable, (dir_ / name).string() + ": cannot write");
  std::ofstream out(dir_ / kTimestampsFile, std::ios::app);
  char line[96];
  std::snprintf(line, sizeof line, "%s,%.9f\n", name, timestamp_s);
  out << line;
  if (!out) return Status(StatusCode::unavailable, (dir_ / kTimestampsFile).string() + ": cannot write");
  last_t_ = timestamp_s;
  ++count_;
  return Status::ok_status();
}

// ---------------------------------------------------------------------------------------
// MemoryFrameSource

MemoryFrameSource::MemoryFrameSource(std::vector<Frame> frames) {
  for (Frame& f : frames)
    if (!push(std::move(f)).ok()) return;
  closed_ = true;
}

Status MemoryFrameSource::push(Frame frame) {
  if (!status_.ok()) return status_;
  if (closed_) return Status(StatusCode::invalid_argument, "memory frames: push after close()");
  if (!std::isfinite(frame.timestamp_s) || (pushed_ > 0 && !(frame.timestamp_s > last_t_))) {
    status_ = Status(StatusCode::out_of_order,
                     "memory frame " + std::to_string(pushed_) + ": time stamp not after the previous");
    return status_;
  }
  last_t_ = frame.timestamp_s;
  frame.sequence = pushed_++;
  frames_.push_back(std::move(frame));
  return Status::ok_status();
}

Status MemoryFrameSource::next(Frame& frame) {
  if (!status_.ok()) return status_;
  if (frames_.empty()) {
    if (closed_) return end_of_stream_status(describe());
    return Status(StatusCode::unavailable, "memory frames: no frame pushed yet (ask frame_ready() first)");
  }
  frame = std::move(frames_.front());
  frames_.pop_front();
  return Status::ok_status();
}

// ---------------------------------------------------------------------------------------

Expected<std::unique_ptr<FrameSource>> open_frame_source(const FrameSourceConfig& c) {
  const auto up = [](auto r) -> Expected<std::unique_ptr<FrameSource>> {
    if (!r) return r.error();
    return std::unique_ptr<FrameSource>(std::move(r.value()));
  };
  switch (c.type) {
    case FrameSourceType::device: {
      DeviceSourceOptions o;
      o.device = c.path;
      o.pipeline = c.pipeline;
      o.width = c.width;
      o.height = c.height;
      o.fps = c.frame_rate_hz;
      return up(DeviceFrameSource::open(o));
    }
    case FrameSourceType::video: return up(VideoFileSource::open(c.path, {c.frame_rate_hz, c.start_time_s}));
    case FrameSourceType::images: return up(ImageDirectorySource::open(c.path, {c.frame_rate_hz, c.start_time_s}));
  }
  return Status(StatusCode::invalid_argument, "unknown frame source type");
}

}  // namespace fsd::vision
