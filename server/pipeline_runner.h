// The hand-off from a connection thread to the worker pool: a parsed request is checked against
// the server's limits, its pipeline's memory reserved, and run on a worker while the connection
// thread watches the deadline and the client; every way it can fail becomes a Failure.
#pragma once
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include "config.h"
#include "core/cancel.h"
#include "http.h"
#include "memory_budget.h"
#include "pipeline.h"
#include "reply.h"
#include "request.h"
#include "worker_pool.h"

namespace dupin::server {

class Metrics;

class PipelineRunner {
 public:
  struct Outcome {
    std::optional<PipelineResult> result;
    Failure failure;  //!< when there is no result
    //! A request for several layout alternatives (variants): the ones after `result`, whose seed
    //! is `seed`, in seed order.
    std::vector<PipelineResult> more;
    int seed = 0;
  };

  struct Job;
  //! A job handed to the pool, for a streamed answer to watch (opaque outside the runner).
  using JobHandle = std::shared_ptr<Job>;
  struct Submission {
    JobHandle job;    //!< null when the request failed before it reached a worker
    Failure failure;  //!< when there is no job
    double timeout = 0;
  };

  PipelineRunner(const ServerConfig& cfg, MemoryBudget& budget, Metrics& metrics);
  PipelineRunner(const PipelineRunner&) = delete;
  PipelineRunner& operator=(const PipelineRunner&) = delete;

  //! Parses with `parse` (which may reserve more of `parse_mem`), runs the pipeline for `req`'s
  //! client, and turns every exception into a Failure. `parse_mem` is released once the job holds
  //! its own estimate. No draining check here: the handlers refuse new requests on arrival, and
  //! one that arrived before SIGTERM is in flight (drain waits for it) even while it is parsed.
  Outcome parse_and_run(const httplib::Request& req, Reservation& parse_mem,
                        const std::function<api::RemeshRequest()>& parse);

  //! The first half of parse_and_run, for a streamed answer: parses, applies the limits, reserves
  //! the memory and submits the job, whose stages and fractions `progress` hears on its worker.
  //! Every failure up to here (bad input, too large, busy) comes back as a plain answer.
  Submission parse_and_submit(const httplib::Request& req, Reservation& parse_mem,
                              const std::function<api::RemeshRequest()>& parse, ProgressCallback progress);
  //! The second half: waits for the job on the connection thread, calling `client_there` about
  //! every 25 ms (false: the client is gone, the job is cancelled and its worker freed); then the
  //! outcome as parse_and_run's.
  Outcome finish(Job& job, double timeout, const std::function<bool()>& client_there);
  //! Whether a worker has started the job (else it is queued).
  static bool started(const Job& job);
  //! Cancels the job if it has not ended (a streamed answer whose client left before its end).
  void abandon(Job& job);

  //! Cancels every job submitted and not finished (the drain's deadline).
  void cancel_all();
  //! Run on the worker before each pipeline; gets the job's cancel token (tests only).
  void set_test_hook(std::function<void(const CancelToken&)> hook);
  const WorkerPool& pool() const { return pool_; }

 private:
  struct TestHooks;
  Submission submit_request(api::RemeshRequest&& request, Reservation& parse_mem, ProgressCallback progress);
  void apply_limits(api::RemeshRequest& r) const;
  TestHooks test_hooks(const api::RemeshRequest& r);
  std::optional<Failure> submit(const std::shared_ptr<Job>& job, const TestHooks& hooks);
  void execute(Job& job, const TestHooks& hooks);
  std::optional<Failure> wait(Job& job, double timeout, const std::function<bool()>& client_there);
  void cancel(Job& job);
  static constexpr std::chrono::milliseconds kCancelGrace{500};
  Outcome collect(Job& job);

  const ServerConfig& cfg_;
  MemoryBudget& budget_;
  Metrics& metrics_;
  std::mutex hook_mutex_;
  std::function<void(const CancelToken&)> test_hook_;
  std::mutex jobs_mutex_;
  std::set<CancelToken*> job_tokens_;  //!< of every job submitted and not finished
  WorkerPool pool_;  //!< last: its destructor runs the jobs still queued, which use the members above
};

}  // namespace dupin::server
