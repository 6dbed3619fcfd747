#pragma once
/// A camera's capture thread for real-time runs: takes one exposure at a time (a copy of
/// the scene), captures it (renders, or renders and detects), and hands back the frame
/// with the time it was done. An exposure that finds the thread still busy is refused, as
/// a real camera pipeline drops frames it cannot keep up with.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "gk/sim/camera_model.hpp"

namespace gk {

template <class Frame>
class CaptureWorker {
public:
  /// Turns the scene at mid-exposure time t (seconds) into frame number n.
  using Capture = std::function<Frame(const Scene& scene, double t, std::int64_t n)>;

  /// Times are seconds since `start` on the steady clock.
  CaptureWorker(Capture capture, std::chrono::steady_clock::time_point start)
      : capture_(std::move(capture)), start_(start), thread_([this] { loop(); }) {}
  ~CaptureWorker() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  CaptureWorker(const CaptureWorker&) = delete;
  CaptureWorker& operator=(const CaptureWorker&) = delete;

  /// False (and the exposure is dropped) while the previous one is still being captured.
  bool submit(std::vector<BallState> balls, std::vector<GroundBox> arm, double radius, double t, std::int64_t n) {
    std::lock_guard lock(mutex_);
    if (job_) return false;
    job_ = Job{std::move(balls), std::move(arm), radius, t, n};
    wake_.notify_all();
    return true;
  }

  struct Done {
    Frame frame;
    double t_done = 0.0;      ///< Seconds since start.
    double processing = 0.0;  ///< Seconds the capture took.
  };
  /// Finished frames, oldest first.
  std::vector<Done> collect() {
    std::lock_guard lock(mutex_);
    std::vector<Done> out;
    out.swap(done_);
    return out;
  }

private:
  struct Job {
    std::vector<BallState> balls;
    std::vector<GroundBox> arm;
    double radius;
    double t;
    std::int64_t n;
  };

  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

  void loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || job_.has_value(); });
      if (stop_) return;
      Job job = std::move(*job_);
      lock.unlock();
      const double t0 = elapsed();
      const Scene scene{&job.balls, std::move(job.arm), job.radius};
      Frame frame = capture_(scene, job.t, job.n);
      const double t1 = elapsed();
      lock.lock();
      done_.push_back({std::move(frame), t1, t1 - t0});
      job_.reset();
    }
  }

  Capture capture_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Job> job_;
  std::vector<Done> done_;
  bool stop_ = false;
  std::thread thread_;  // last: it starts running in the constructor
};

} // namespace gk
