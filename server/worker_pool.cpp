// Bounded worker pool for pipelines, with replacement of workers stuck in cancelled jobs.
#include "worker_pool.h"

#include <algorithm>

namespace dupin::server {

WorkerPool::WorkerPool(int workers, int queue_capacity, int max_retiring)
    : workers_(std::max(1, workers)),
      capacity_(std::max(0, queue_capacity)),
      max_retiring_(max_retiring > 0 ? max_retiring : std::max(1, workers)) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (int i = 0; i < workers_; ++i) start_worker();
  supervisor_ = std::thread([this] { supervise(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  supervisor_cv_.notify_all();
  supervisor_.join();
  // No thread is started once stop_ is set, so the list is final here.
  for (auto& t : threads_) t.join();
}

void WorkerPool::start_worker() { threads_.emplace_back([this] { run(); }); }

bool WorkerPool::try_submit(std::function<void()> job, Ticket* ticket) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return false;
    const int idle = workers_ - busy_;
    // Jobs already queued will take the idle workers first.
    const int waiting_after = static_cast<int>(jobs_.size()) + 1 - std::max(0, idle);
    if (waiting_after > capacity_) return false;
    const Ticket t = next_ticket_++;
    jobs_.push_back({t, std::move(job)});
    if (ticket) *ticket = t;
  }
  cv_.notify_one();
  return true;
}

void WorkerPool::abandon_after(Ticket ticket, std::chrono::milliseconds grace) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = running_.find(ticket);
    if (it == running_.end()) return;  // finished, or still queued (it will see its cancel first)
    it->second.abandon_at = std::min(it->second.abandon_at, std::chrono::steady_clock::now() + grace);
  }
  supervisor_cv_.notify_all();
}

int WorkerPool::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(jobs_.size());
}

int WorkerPool::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_;
}

int WorkerPool::retiring() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return retiring_;
}

bool WorkerPool::saturated() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const int idle = workers_ - busy_;
  return static_cast<int>(jobs_.size()) + 1 - std::max(0, idle) > capacity_;
}

void WorkerPool::supervise() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    for (const auto id : finished_) {
      auto t = std::find_if(threads_.begin(), threads_.end(), [&](const std::thread& x) { return x.get_id() == id; });
      if (t == threads_.end()) continue;
      std::thread done = std::move(*t);
      threads_.erase(t);
      lock.unlock();
      done.join();
      lock.lock();
    }
    finished_.clear();
    auto next = std::chrono::steady_clock::time_point::max();
    const auto now = std::chrono::steady_clock::now();
    for (auto& [ticket, r] : running_) {
      if (r.retired) continue;
      if (r.abandon_at > now) {
        next = std::min(next, r.abandon_at);
      } else if (retiring_ < max_retiring_) {
        // The job's thread finishes it and then ends; a new thread takes its place.
        r.retired = true;
        --busy_;
        ++retiring_;
        start_worker();
      }
    }
    if (next == std::chrono::steady_clock::time_point::max())
      supervisor_cv_.wait_for(lock, std::chrono::milliseconds(100));
    else
      supervisor_cv_.wait_until(lock, next);
  }
}

void WorkerPool::run() {
  for (;;) {
    Queued q;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping and nothing left
      q = std::move(jobs_.front());
      jobs_.pop_front();
      ++busy_;
      running_[q.ticket] = {};
    }
    try {
      q.job();
    } catch (...) {
      // Jobs report their own errors; never let one take a worker down.
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const bool retired = running_[q.ticket].retired;
    running_.erase(q.ticket);
    if (retired) {
      --retiring_;
      finished_.push_back(std::this_thread::get_id());
      supervisor_cv_.notify_all();
      return;  // a replacement already serves the queue
    }
    --busy_;
  }
}

}  // namespace dupin::server
