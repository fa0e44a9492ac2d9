// SPDX-License-Identifier: MIT
#include "fsd/car/perception_worker.hpp"

#include <algorithm>
#include <exception>
#include <iterator>
#include <system_error>
#include <utility>

namespace fsd::car {

namespace {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

Expected<std::unique_ptr<PerceptionWorker>> PerceptionWorker::start(CarCameras cameras,
                                                                    PerceptionWorkerOptions options) {
  if (!(options.idle_wait.count() > 0)) return Status(StatusCode::invalid_argument, "idle_wait must be > 0");
  if (options.queue_capacity < 1) return Status(StatusCode::invalid_argument, "queue_capacity must be >= 1");
  if (!options.clock) options.clock = steady_now_ns;
  std::unique_ptr<PerceptionWorker> w(new PerceptionWorker(std::move(cameras), std::move(options)));
  try {
    w->thread_ = std::thread([p = w.get()] { p->loop(); });
  } catch (const std::system_error& e) {
    std::string why("cannot start the perception thread: ");
    why.append(e.what());
    return Status(StatusCode::unavailable, why);
  }
  return w;
}

PerceptionWorker::PerceptionWorker(CarCameras cameras, PerceptionWorkerOptions options)
    : cameras_(std::move(cameras)), options_(std::move(options)), size_(cameras_.size()) {}

PerceptionWorker::~PerceptionWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void PerceptionWorker::loop() {
  std::vector<ConeFrameRecord> local;
  long frames_before = 0;
  while (true) {
    local.clear();
    Status st;
    bool done = false;
    double ms = 0.0;
    long frames_after = frames_before;
    try {
      const std::int64_t t = options_.clock();
      const auto start = std::chrono::steady_clock::now();
      st = cameras_.poll(t, local);
      ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      done = st.ok() && cameras_.done();
      frames_after = cameras_.counts().frames;
    } catch (const std::exception& e) {  // OpenCV, allocation: stop with an error, not std::terminate
      std::string why("perception thread: ");
      why.append(e.what());
      st = Status(StatusCode::internal, why);
    }
    const bool worked = frames_after != frames_before || !local.empty();
    frames_before = frames_after;

    std::unique_lock<std::mutex> lock(mutex_);
    ++counts_.polls;
    counts_.max_poll_ms = std::max(counts_.max_poll_ms, ms);
    counts_.cameras = cameras_.counts();
    counts_.cone_frames += static_cast<long>(local.size());
    // A poll's frames are in arrival order; one can, rarely, have arrived before a frame an
    // earlier poll handed out (its group was processed later): insert each in order.
    for (ConeFrameRecord& r : local) {
      const auto at = std::upper_bound(queue_.begin(), queue_.end(), r.arrival_ns,
                                       [](std::int64_t a, const ConeFrameRecord& q) { return a < q.arrival_ns; });
      queue_.insert(at, std::move(r));
    }
    if (queue_.size() > options_.queue_capacity) {
      const std::size_t excess = queue_.size() - options_.queue_capacity;
      queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(excess));
      counts_.dropped += static_cast<long>(excess);
    }
    counts_.max_queue = std::max(counts_.max_queue, queue_.size());
    if (!st.ok()) error_ = std::move(st);
    cameras_done_ = done;
    const bool finished = !error_.ok() || done;
    if (!finished && !worked) wake_.wait_for(lock, options_.idle_wait, [&] { return stop_; });
    if (finished || stop_) {
      stopped_ = true;
      return;
    }
  }
}

Status PerceptionWorker::take(std::vector<ConeFrameRecord>& out, std::int64_t up_to_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto end = std::upper_bound(queue_.begin(), queue_.end(), up_to_ns,
                                    [](std::int64_t t, const ConeFrameRecord& q) { return t < q.arrival_ns; });
  out.insert(out.end(), std::make_move_iterator(queue_.begin()), std::make_move_iterator(end));
  queue_.erase(queue_.begin(), end);
  return error_;
}

bool PerceptionWorker::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cameras_done_ && queue_.empty();
}

bool PerceptionWorker::stopped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stopped_;
}

PerceptionWorkerCounts PerceptionWorker::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

}  // namespace fsd::car
