// graspd/server/service/worker_pool.cpp
#include "server/service/worker_pool.h"

#include <stdexcept>

#include "server/service/logging.h"

namespace graspd::service {

WorkerPool::WorkerPool(int workers, int queue_capacity) : queue_capacity_(queue_capacity) {
  if (workers < 1 || queue_capacity < 0) {
    throw std::invalid_argument("WorkerPool: need at least one worker and a queue capacity >= 0");
  }
  threads_.reserve(static_cast<std::size_t>(workers));
  for (int i = 0; i < workers; ++i)
    threads_.emplace_back([this] { Run(); });
}

WorkerPool::~WorkerPool() {
  Stop();
}

bool WorkerPool::TrySubmit(Job job) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return false;
    // A job may start at once when a worker is idle, so capacity counts waiting jobs only.
    const int idle = static_cast<int>(threads_.size()) - running_.load();
    if (static_cast<int>(queue_.size()) >= queue_capacity_ + std::max(idle, 0)) return false;
    queue_.push_back(std::move(job));
  }
  wake_.notify_one();
  return true;
}

int WorkerPool::queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(queue_.size());
}

void WorkerPool::Stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

void WorkerPool::Run() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      job = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    try {
      job();
    } catch (const std::exception& e) {
      // Jobs report their own errors; one that escapes is a bug, logged, and the pool goes on.
      Log(LogLevel::kError, "job threw", {{"what", std::string(e.what())}});
    } catch (...) {
      Log(LogLevel::kError, "job threw a non-standard exception");
    }
    --running_;
  }
}

}  // namespace graspd::service
