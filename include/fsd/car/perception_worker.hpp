// SPDX-License-Identifier: MIT
#pragma once
// The car's camera perception on its own thread: PerceptionWorker owns a CarCameras and
// runs its poll() (detect, fit, dedup: ~28 ms for two 960x600 frames) on a worker thread,
// so the control loop only collects the finished cone frames with a non-blocking take().
//
// Why: CarCameras::poll() on the loop's thread delays every tick that comes with a new
// camera frame by the processing time, nearly three 10 ms periods. On the worker the
// processing overlaps the ticks: take() only moves the records already made out of a
// queue (a lock, a few moves), so the tick stays on time and the cone frames reach the
// stack at the first tick after they are finished.
//
// Threading.
//  - The worker thread alone touches the CarCameras (its frame sources, detector, fitters,
//    deduplicator) after start(): it loops `t = clock(); cameras.poll(t, local);` and moves
//    the cone frames of `local` into the queue. A LiveFrameSource inside it has its own
//    capture thread and lock (vision/live_frame_source.hpp); poll() never blocks on it.
//  - mutex_ guards what the two threads share: the queue of cone frames not yet taken (in
//    arrival order), the sticky error, the done/stopped flags, the stop request and the
//    counters (with a copy of the CarCameras counts taken after each poll). The worker
//    holds it only to publish a poll's results, never while processing; take(), done(),
//    stopped() and counts() hold it for a few moves/copies only, so the loop never waits
//    for perception.
//  - Bounded queue: at most queue_capacity cone frames wait for take(); when a poll's
//    frames would exceed it the oldest waiting ones are dropped (counted in `dropped`), so
//    a loop that stops taking costs bounded memory and, when it resumes, gets the newest.
//  - Idle wait: when a poll processed no frame and handed out nothing, the worker waits
//    `idle_wait` (default 1 ms) on a condition variable (woken at once by the destructor)
//    before it polls again. It cannot wait on the cameras themselves (CarCameras hides its
//    sources, and a camera may be a recorded one), so a frame that becomes ready just after
//    a poll waits up to idle_wait (+ the scheduler's timer slack, ~0.05 ms) before its
//    processing starts: ~1 ms of latency for ~1000 cheap wake-ups a second, against the
//    ~28 ms the processing takes. After a poll that did work it polls again at once.
//  - The destructor sets the stop flag, wakes the worker and joins it: within one poll
//    (the processing of the group of frames it is in, ~28 ms), never waiting for a camera.
//
// Clocks and repeatability. The worker polls at clock() (default: steady_clock, the clock
// device cameras and the SocketCAN bus stamp with; injectable for tests). Arrival stamps
// are CarCameras's: capture + the measured processing time (or the fixed
// processing_latency_s). With live cameras and measured times such a run is not
// bit-repeatable, by design: it is live. With recorded sources, a fixed latency and a clock
// the caller advances, the worker gives exactly the cone frames a single-threaded
// CarCameras gives over the same frames (tests/car/perception_worker_test.cpp); fsd-car
// nevertheless keeps the single-threaded poll for recorded sources, on the loop's clock.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "fsd/car/cameras.hpp"

namespace fsd::car {

struct PerceptionWorkerOptions {
  /// The loop's clock [ns]; empty: std::chrono::steady_clock. Called on the worker thread.
  std::function<std::int64_t()> clock;
  /// How long the worker waits after a poll that found nothing to do (> 0).
  std::chrono::microseconds idle_wait{1000};
  /// Cone frames kept for take() (>= 1). A loop that stops taking (stalled, or stepped far
  /// behind) would otherwise let the queue grow without bound; past this many the oldest
  /// are dropped and counted (PerceptionWorkerCounts::dropped). 64 is 1.6 s of two cameras
  /// at 20 Hz: far more than a tick ever leaves waiting (the queue holds one or two).
  std::size_t queue_capacity = 64;
};

struct PerceptionWorkerCounts {
  long polls = 0;                 ///< CarCameras::poll() calls
  long cone_frames = 0;           ///< cone frames the worker produced (queued)
  std::size_t max_queue = 0;      ///< the most cone frames waiting for take() at once
  long dropped = 0;               ///< the oldest cone frames dropped with queue_capacity waiting
  double max_poll_ms = 0.0;       ///< the longest poll() (steady_clock, whatever the clock)
  CarCameraCounts cameras;        ///< CarCameras's counts after the latest poll
};

class PerceptionWorker {
 public:
  /// Starts the thread on `cameras`: invalid_argument for a non-positive idle_wait or a
  /// zero queue_capacity, unavailable when the thread cannot be started.
  static Expected<std::unique_ptr<PerceptionWorker>> start(CarCameras cameras, PerceptionWorkerOptions options = {});

  /// Sets the stop flag, wakes the thread and joins it (see above).
  ~PerceptionWorker();
  PerceptionWorker(const PerceptionWorker&) = delete;
  PerceptionWorker& operator=(const PerceptionWorker&) = delete;

  /// Never blocks (beyond the lock). Appends the cone frames the worker has made that have
  /// arrived by its clock and, of those, the ones with arrival_ns <= up_to_ns (a tick that
  /// is stepped late gets only what had arrived by its time, as poll(tick) gives), in
  /// arrival order, and removes them from the queue. After a CarCameras error (named after
  /// the camera, as CarCameras names it) the worker has stopped; take() then still appends
  /// the cone frames made before it and returns the error, every time (sticky).
  Status take(std::vector<ConeFrameRecord>& out, std::int64_t up_to_ns = std::numeric_limits<std::int64_t>::max());
  /// Every source ended, every cone frame was made and taken.
  bool done() const;
  /// The thread has finished its loop: done, an error, or stopping.
  bool stopped() const;
  /// A consistent snapshot of the counters.
  PerceptionWorkerCounts counts() const;
  std::size_t size() const noexcept { return size_; }  ///< cameras

 private:
  PerceptionWorker(CarCameras cameras, PerceptionWorkerOptions options);
  void loop();

  CarCameras cameras_;  ///< the worker thread's alone once started
  const PerceptionWorkerOptions options_;
  const std::size_t size_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;  ///< the stop request
  // Guarded by mutex_:
  std::vector<ConeFrameRecord> queue_;  ///< made, arrived, not yet taken; arrival order
  Status error_;                        ///< sticky
  bool cameras_done_ = false;           ///< CarCameras::done() after the latest poll
  bool stopped_ = false;
  bool stop_ = false;
  PerceptionWorkerCounts counts_;

  std::thread thread_;  // last: started after every member it uses exists
};

}  // namespace fsd::car
