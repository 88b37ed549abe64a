// Bounded worker pool for pipelines: N threads, at most `capacity` jobs waiting; a full queue
// refuses new jobs (the server answers 503) instead of letting latency grow without bound.
#pragma once
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dupin::server {

class WorkerPool {
 public:
  WorkerPool(int workers, int queue_capacity);
  ~WorkerPool();  //!< runs the jobs still queued, then joins
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  //! Queues `job`; false (job dropped) when `capacity` jobs already wait or the pool is stopping.
  //! A job is accepted at once when a worker is idle even with capacity 0.
  bool try_submit(std::function<void()> job);

  int workers() const { return static_cast<int>(threads_.size()); }
  int capacity() const { return capacity_; }
  int queued() const;
  int busy() const;
  //! Queue full and every worker busy: the next job would be refused.
  bool saturated() const;

 private:
  void run();

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  int capacity_;
  int busy_ = 0;
  bool stop_ = false;
};

}  // namespace dupin::server
