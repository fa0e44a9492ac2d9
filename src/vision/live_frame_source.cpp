// SPDX-License-Identifier: MIT
#include "fsd/vision/live_frame_source.hpp"

#include <exception>
#include <system_error>
#include <utility>

namespace fsd::vision {

LiveFrameSource::LiveFrameSource(std::unique_ptr<FrameSource> inner, std::string name)
    : inner_(std::move(inner)), name_(std::move(name)) {}

Expected<std::unique_ptr<LiveFrameSource>> LiveFrameSource::start(std::unique_ptr<FrameSource> inner) {
  if (!inner) return Status(StatusCode::invalid_argument, "live frame source: no inner frame source");
  // describe() is read here, before the thread exists, so the consumer never calls into
  // the inner source while the thread uses it.
  std::string name = inner->describe();
  std::unique_ptr<LiveFrameSource> live(new LiveFrameSource(std::move(inner), std::move(name)));
  try {
    live->thread_ = std::thread(&LiveFrameSource::capture_loop, live.get());
  } catch (const std::system_error& e) {
    return Status(StatusCode::unavailable, live->name_ + ": cannot start the capture thread: " + e.what());
  }
  return live;
}

LiveFrameSource::~LiveFrameSource() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

void LiveFrameSource::capture_loop() {
  Frame local;  // the inner source writes here; only this thread touches it
  while (true) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) return;
    }
    Status s;
    Frame published;
    try {
      s = inner_->next(local);
      // A new buffer per frame: the consumer may still hold the previous one, and the
      // inner source may overwrite `local`'s buffer in its next call.
      if (s.ok()) published = Frame{local.image.clone(), local.timestamp_s, 0};
    } catch (const std::exception& e) {  // OpenCV throws cv::Exception; no exception leaves the thread
      s = Status(StatusCode::internal, std::string("exception: ") + e.what());
    }
    const bool stopped = !s.ok();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!stopped) {
        ++counts_.captured;
        if (counts_.held) ++counts_.dropped;  // the consumer did not take it in time
        held_ = std::move(published);         // releases the dropped frame's buffer
        counts_.held = true;
      } else {
        if (!end_of_stream(s) && s.message().find(name_) == std::string::npos)
          s = Status(s.code(), name_ + ": " + s.message());
        final_ = std::move(s);
        ended_ = true;
      }
    }
    ready_cv_.notify_all();
    if (stopped) return;
  }
}

Status LiveFrameSource::next(Frame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (counts_.held) {
    frame.image = std::move(held_.image);  // the only reference: the thread publishes a new buffer next time
    frame.timestamp_s = held_.timestamp_s;
    frame.sequence = counts_.handed_out++;
    held_.image.release();
    counts_.held = false;
    return Status::ok_status();
  }
  if (ended_) return final_;
  return Status(StatusCode::unavailable, name_ + ": no new frame yet (ask frame_ready() first)");
}

bool LiveFrameSource::frame_ready() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_.held || ended_;
}

bool LiveFrameSource::wait_for_frame(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return ready_cv_.wait_for(lock, timeout, [this] { return counts_.held || ended_; });
}

LiveFrameCounts LiveFrameSource::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

}  // namespace fsd::vision
