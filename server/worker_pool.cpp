// Bounded worker pool for pipelines.
#include "worker_pool.h"

#include <algorithm>

namespace dupin::server {

WorkerPool::WorkerPool(int workers, int queue_capacity) : capacity_(std::max(0, queue_capacity)) {
  for (int i = 0; i < std::max(1, workers); ++i) threads_.emplace_back([this] { run(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
}

bool WorkerPool::try_submit(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return false;
    const int idle = static_cast<int>(threads_.size()) - busy_;
    // Jobs already queued will take the idle workers first.
    const int waiting_after = static_cast<int>(jobs_.size()) + 1 - std::max(0, idle);
    if (waiting_after > capacity_) return false;
    jobs_.push_back(std::move(job));
  }
  cv_.notify_one();
  return true;
}

int WorkerPool::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(jobs_.size());
}

int WorkerPool::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

bool WorkerPool::saturated() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const int idle = static_cast<int>(threads_.size()) - busy_;
  return static_cast<int>(jobs_.size()) + 1 - std::max(0, idle) > capacity_;
}

void WorkerPool::run() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping and nothing left
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++busy_;
    }
    try {
      job();
    } catch (...) {
      // Jobs report their own errors; never let one take a worker down.
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
  }
}

}  // namespace dupin::server
