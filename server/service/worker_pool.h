// graspd/server/service/worker_pool.h: the fixed pool of threads that runs planning and
// physics, so gRPC's threads never do.
//
// TrySubmit never blocks: when `queue_capacity` jobs already wait it returns false and the
// caller answers RESOURCE_EXHAUSTED. Each job gets a JobControl it should poll (ShouldStop) so
// that a cancelled call or a passed deadline stops the work promptly. Stop() lets running jobs
// finish, drops nothing that was accepted (queued jobs still run, seeing ShouldStop() true when
// their call was cancelled), and joins the threads.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace graspd::service {

// Shared between a call and its job.
class JobControl {
 public:
  using Clock = std::chrono::steady_clock;
  explicit JobControl(Clock::time_point deadline = Clock::time_point::max())
      : deadline_(deadline) {}
  void Cancel() { cancelled_ = true; }
  bool cancelled() const { return cancelled_.load(); }
  bool DeadlinePassed() const { return Clock::now() >= deadline_; }
  bool ShouldStop() const { return cancelled() || DeadlinePassed(); }
  // For plugins and libraries that take a plain flag.
  const std::atomic<bool>* cancelled_flag() const { return &cancelled_; }

 private:
  std::atomic<bool> cancelled_{false};
  Clock::time_point deadline_;
};

class WorkerPool {
 public:
  using Job = std::function<void()>;
  WorkerPool(int workers, int queue_capacity);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // False when the queue is full or the pool is stopping.
  bool TrySubmit(Job job);
  void Stop();

  int workers() const { return static_cast<int>(threads_.size()); }
  int queue_capacity() const { return queue_capacity_; }
  int queued() const;
  int running() const { return running_.load(); }

 private:
  void Run();
  const int queue_capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  std::atomic<int> running_{0};
  std::vector<std::thread> threads_;
};

}  // namespace graspd::service
