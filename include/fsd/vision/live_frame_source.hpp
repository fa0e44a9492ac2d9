// SPDX-License-Identifier: MIT
#pragma once
// A live camera for a loop that must not block: LiveFrameSource runs another source (a
// DeviceFrameSource, whose next() blocks in cv::VideoCapture::grab() until the camera's
// next frame) on a capture thread and hands out only the newest frame it captured.
//
// Newest frame only, because a live camera must not build up lag: when the consumer
// reads more slowly than the camera delivers, the frames it did not read are dropped
// (and counted), never queued, so what it gets is never older than one frame period
// plus its own polling interval.
//
// Threading. One capture thread calls the inner source's next() in a loop, outside the
// lock, into a Frame only it touches; it then deep-copies (cv::Mat::clone) the image into
// a new buffer and, under the mutex, replaces the held frame with it. A published buffer
// is never written again by the thread (the inner source may reuse its own buffer: the
// device source's image shares the capture's internal one), so the image next() hands
// out belongs to the consumer alone. next(), frame_ready() and counts() take the same
// mutex for a few assignments only; none of them waits for the camera.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "fsd/core/status.hpp"
#include "fsd/vision/frame_source.hpp"

namespace fsd::vision {

struct LiveFrameCounts {
  std::uint64_t captured = 0;    ///< frames the inner source delivered
  std::uint64_t handed_out = 0;  ///< frames next() returned
  std::uint64_t dropped = 0;     ///< replaced by a newer frame before next() took them
  bool held = false;             ///< a captured frame waits for next()
  // Always captured == handed_out + dropped + held.
};

class LiveFrameSource final : public FrameSource {
 public:
  /// Starts the capture thread on `inner`: invalid_argument for no source, unavailable
  /// when the thread cannot be started. `inner`'s next() must either block until a frame
  /// (a device) or answer at once (files, a closed MemoryFrameSource): the thread takes
  /// any non-ok Status as the end of the stream, so a source fed while it runs (an open
  /// MemoryFrameSource, "no frame pushed yet") is not a valid inner source.
  static Expected<std::unique_ptr<LiveFrameSource>> start(std::unique_ptr<FrameSource> inner);

  /// Stops the thread: sets the stop flag and joins. The thread sees the flag when the
  /// inner next() it is in returns, within one frame period for a device (OpenCV's V4L2
  /// backend gives up on a silent camera after its select timeout). An inner source that
  /// blocks forever blocks this destructor.
  ~LiveFrameSource() override;
  LiveFrameSource(const LiveFrameSource&) = delete;
  LiveFrameSource& operator=(const LiveFrameSource&) = delete;

  /// Never blocks. ok: the newest captured frame not yet handed out (time stamp and image
  /// of the inner source, sequence renumbered 0, 1, 2, ... over the frames handed out).
  /// Without one: the inner source's end of stream or error once the thread has stopped
  /// at it (after the last frame it captured was handed out; it then sticks; an error is
  /// prefixed with the source's name unless it names it already), else unavailable
  /// ("no new frame yet").
  Status next(Frame& frame) override;
  /// The inner source's, as read when started.
  std::string describe() const override { return name_; }
  /// A frame newer than the last handed out is held, or the stream ended or failed.
  bool frame_ready() const override;

  /// Waits (on a condition variable) until frame_ready() or `timeout`; returns
  /// frame_ready(). For a consumer that may block, and for tests.
  bool wait_for_frame(std::chrono::milliseconds timeout) const;
  /// A consistent snapshot of the counters.
  LiveFrameCounts counts() const;

 private:
  LiveFrameSource(std::unique_ptr<FrameSource> inner, std::string name);
  void capture_loop();

  std::unique_ptr<FrameSource> inner_;  ///< used by the capture thread only
  const std::string name_;

  mutable std::mutex mutex_;
  mutable std::condition_variable ready_cv_;  ///< a frame was published or the stream ended
  // Guarded by mutex_:
  Frame held_;               ///< the newest captured frame (when counts_.held)
  LiveFrameCounts counts_;
  bool ended_ = false;       ///< the thread stopped; final_ is what next() returns then
  Status final_;
  bool stop_ = false;        ///< set by the destructor

  std::thread thread_;  // last: started after every member it uses exists
};

}  // namespace fsd::vision
