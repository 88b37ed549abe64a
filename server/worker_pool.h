// Bounded worker pool for pipelines: N threads, at most `capacity` jobs waiting; a full queue
// refuses new jobs (the server answers 503) instead of letting latency grow without bound.
// A cancelled job that does not return within its grace time (a stage inside one long sparse
// factorisation, which cannot be interrupted) gives its worker up: a new thread takes the slot
// and the old one ends when the job returns, so cancelled work never holds the service.
#pragma once
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <list>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

namespace dupin::server {

class WorkerPool {
 public:
  using Ticket = std::uint64_t;

  //! `max_retiring`: most threads that may be finishing abandoned jobs at once (beyond it a
  //! cancelled job keeps its worker until it returns); 0 means `workers`.
  WorkerPool(int workers, int queue_capacity, int max_retiring = 0);
  ~WorkerPool();  //!< runs the jobs still queued, then joins (abandoned ones too)
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  //! Queues `job`; false (job dropped) when `capacity` jobs already wait or the pool is stopping.
  //! A job is accepted at once when a worker is idle even with capacity 0. `ticket`, when given,
  //! names the job for `abandon_after`.
  bool try_submit(std::function<void()> job, Ticket* ticket = nullptr);

  //! The job was cancelled: if it is still running after `grace`, its worker is replaced.
  void abandon_after(Ticket ticket, std::chrono::milliseconds grace);

  int workers() const { return workers_; }
  int capacity() const { return capacity_; }
  int queued() const;
  int busy() const;      //!< workers running a job (abandoned jobs not counted)
  int retiring() const;  //!< threads still finishing an abandoned job
  //! Queue full and every worker busy: the next job would be refused.
  bool saturated() const;

 private:
  struct Queued {
    Ticket ticket;
    std::function<void()> job;
  };
  struct Running {
    std::chrono::steady_clock::time_point abandon_at = std::chrono::steady_clock::time_point::max();
    bool retired = false;
  };
  void run();
  void supervise();
  void start_worker();  //!< with mutex_ held

  const int workers_;
  const int capacity_;
  const int max_retiring_;
  mutable std::mutex mutex_;
  std::condition_variable cv_, supervisor_cv_;
  std::deque<Queued> jobs_;
  std::map<Ticket, Running> running_;
  std::list<std::thread> threads_;
  std::vector<std::thread::id> finished_;  //!< retired threads that have ended, to be joined
  std::thread supervisor_;
  Ticket next_ticket_ = 1;
  int busy_ = 0;
  int retiring_ = 0;
  bool stop_ = false;
};

}  // namespace dupin::server
