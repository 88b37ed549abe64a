// Connection thread pool for cpp-httplib (slow clients / "slowloris").
// httplib 0.11 serves each connection on one pool thread from the first header byte to the last
// response byte, and its read timeout is per read: a client sending its headers one byte every
// few seconds holds a thread indefinitely. With a fixed pool (httplib's ThreadPool) a few dozen
// such connections leave no thread for /livez or real requests. This pool keeps `core` threads
// and, when a connection arrives while none is idle, starts another, up to `max`; the extra ones
// end after `idle` without work. Slow connections then cost only their own threads, and it
// takes `max` of them (not `core`) to starve the server.
#pragma once
#include "http.h"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <list>
#include <mutex>
#include <thread>
#include <vector>

namespace dupin::server {

class ElasticThreadPool : public httplib::TaskQueue {
 public:
  ElasticThreadPool(size_t core, size_t max, std::chrono::milliseconds idle = std::chrono::seconds(30))
      : core_(std::max<size_t>(core, 1)), max_(std::max(max, std::max<size_t>(core, 1))), idle_timeout_(idle) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = 0; i < core_; ++i) spawn(true);
  }
  ElasticThreadPool(const ElasticThreadPool&) = delete;
  ElasticThreadPool& operator=(const ElasticThreadPool&) = delete;
  ~ElasticThreadPool() override { shutdown(); }

  void enqueue(std::function<void()> fn) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      jobs_.push_back(std::move(fn));
      if (jobs_.size() > idle_ && live_ < max_) spawn(false);
    }
    cv_.notify_one();
  }

  //! Runs the jobs already queued, then joins every thread (httplib calls it when listen ends).
  void shutdown() override {
    std::list<std::thread> all;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (shut_) return;
      shut_ = true;
      all.swap(threads_);
    }
    cv_.notify_all();
    for (auto& t : all) t.join();
  }

  size_t threads() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return live_;
  }

 private:
  void spawn(bool core) {  // under mutex_
    reap();
    ++live_;
    threads_.emplace_back([this, core] { run(core); });
  }

  // Joins the extra threads that have ended (under mutex_: they released it before ending).
  void reap() {
    for (auto id : ended_)
      for (auto it = threads_.begin(); it != threads_.end(); ++it)
        if (it->get_id() == id) {
          it->join();
          threads_.erase(it);
          break;
        }
    ended_.clear();
  }

  void run(bool core) {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      ++idle_;
      const auto ready = [&] { return !jobs_.empty() || shut_; };
      if (core)
        cv_.wait(lock, ready);
      else
        cv_.wait_for(lock, idle_timeout_, ready);
      --idle_;
      if (jobs_.empty()) {
        if (shut_ || !core) break;  // shut down, or an extra thread idle for idle_timeout_
        continue;
      }
      auto fn = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      fn();
      lock.lock();
    }
    --live_;
    if (!shut_) ended_.push_back(std::this_thread::get_id());
  }

  const size_t core_, max_;
  const std::chrono::milliseconds idle_timeout_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  std::list<std::thread> threads_;
  std::vector<std::thread::id> ended_;
  size_t live_ = 0, idle_ = 0;
  bool shut_ = false;
};

}  // namespace dupin::server
