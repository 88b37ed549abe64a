// The worker-pool hand-off of dupin-server: limits, memory, deadline, disconnect, failures.
#include "pipeline_runner.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "access_log.h"
#include "core/errors.h"
#include "error_codes.h"
#include "memory_estimate.h"
#include "metrics.h"
#include "peer.h"

namespace dupin::server {

using Clock = std::chrono::steady_clock;

// One pipeline run handed from a connection thread to a worker.
struct PipelineRunner::Job {
  CancelToken token;
  api::RemeshRequest request;
  ProgressCallback progress;  //!< a streamed answer's, on the worker
  std::atomic<bool> running{false};
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  std::optional<PipelineResult> result;
  std::vector<PipelineResult> more;  //!< the further layout alternatives (request.variants > 1)
  std::exception_ptr error;
  Clock::time_point submitted = Clock::now(), started, finished;
  std::unique_ptr<Reservation> memory;  //!< the pipeline's estimate, held until the job ends (not the answer)
  WorkerPool::Ticket ticket = 0;        //!< its name in the pool, to give its worker up when cancelled
};

// What the _test_* params (test hooks only) and set_test_hook ask of one job.
struct PipelineRunner::TestHooks {
  double sleep_ms = 0;      //!< _test_sleep_ms: the worker waits this long (cancellable) first
  ProgressCallback progress;  //!< _test_fail_stage: throws when that stage starts
  std::function<void(const CancelToken&)> hook;
};

PipelineRunner::PipelineRunner(const ServerConfig& cfg, MemoryBudget& budget, Metrics& metrics)
    : cfg_(cfg), budget_(budget), metrics_(metrics), pool_(cfg.effective_workers(), cfg.queue) {}

void PipelineRunner::set_test_hook(std::function<void(const CancelToken&)> hook) {
  std::lock_guard<std::mutex> lock(hook_mutex_);
  test_hook_ = std::move(hook);
}

void PipelineRunner::cancel_all() {
  std::lock_guard<std::mutex> lock(jobs_mutex_);
  for (CancelToken* t : job_tokens_) t->cancel();
}

namespace {

// An alternative that repeats an earlier layout says so, in its warnings and the answer's: where
// singularities pin the lattice's position and the curvature its direction, a seed has nothing
// left to change (docs/guidance.md).
void flag_repeated_layouts(PipelineResult& first, std::vector<PipelineResult>& more, int first_seed) {
  std::vector<int> repeated;
  for (size_t i = 0; i < more.size(); ++i) {
    const PipelineResult* same = more[i].mesh.V == first.mesh.V && more[i].mesh.F == first.mesh.F ? &first : nullptr;
    int same_seed = first_seed;
    for (size_t k = 0; !same && k < i; ++k)
      if (more[i].mesh.V == more[k].mesh.V && more[i].mesh.F == more[k].mesh.F) same = &more[k], same_seed = first_seed + int(k) + 1;
    if (!same) continue;
    const int seed = first_seed + int(i) + 1;
    more[i].warnings.push_back("variants: seed " + std::to_string(seed) + " gives the same layout as seed " +
                               std::to_string(same_seed) +
                               ": on this surface the singularities fix the lattice and the curvature its direction");
    repeated.push_back(seed);
  }
  if (repeated.empty()) return;
  std::string seeds;
  for (int s : repeated) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  first.warnings.push_back("variants: seed(s) " + seeds + " repeat an earlier layout (nothing on this surface is left to vary)");
}

// Every way parsing and submitting a request can fail, as the failure it answers.
Failure request_failure(std::exception_ptr ep) {
  try {
    std::rethrow_exception(ep);
  } catch (const Error& e) {
    return failure_from(e);
  } catch (const nlohmann::json::exception& e) {
    return Failure(ErrorCode::InvalidInput, std::string("request: ") + e.what(), "body");
  } catch (const std::bad_alloc&) {
    return Failure(ErrorCode::TooLarge, "request: not enough memory for this mesh", "body");
  } catch (const std::exception& e) {
    return Failure(ErrorCode::Internal, std::string("request: ") + e.what());
  }
}

}  // namespace

PipelineRunner::Outcome PipelineRunner::parse_and_run(const httplib::Request& req, Reservation& parse_mem,
                                                      const std::function<api::RemeshRequest()>& parse) {
  Outcome out;
  try {
    api::RemeshRequest r = parse();
    Submission s = submit_request(std::move(r), parse_mem, {});
    if (!s.job) return {std::nullopt, std::move(s.failure), {}, 0};
    int fd = -2;  // looked up on the first tick: most requests finish before
    return finish(*s.job, s.timeout, [&] {
      if (fd == -2) fd = find_connection_fd(req);
      return !peer_gone(fd);
    });
  } catch (...) {
    out.failure = request_failure(std::current_exception());
  }
  return out;
}

PipelineRunner::Submission PipelineRunner::parse_and_submit(const httplib::Request&, Reservation& parse_mem,
                                                            const std::function<api::RemeshRequest()>& parse,
                                                            ProgressCallback progress) {
  try {
    return submit_request(parse(), parse_mem, std::move(progress));
  } catch (...) {
    return {nullptr, request_failure(std::current_exception())};
  }
}

PipelineRunner::Outcome PipelineRunner::finish(Job& job, double timeout, const std::function<bool()>& client_there) {
  if (auto f = wait(job, timeout, client_there)) return {std::nullopt, std::move(*f), {}, 0};
  return collect(job);
}

bool PipelineRunner::started(const Job& job) { return job.running.load(); }

void PipelineRunner::abandon(Job& job) {
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    if (job.done || job.token.is_cancelled()) return;  // ended, or cancelled by wait already
  }
  cancel(job);
  metrics_.cancelled("disconnect");
}

void PipelineRunner::apply_limits(api::RemeshRequest& r) const {
  if (r.request_params.is_object())
    for (auto it = r.request_params.begin(); it != r.request_params.end(); ++it)
      if (it.key().rfind("_test_", 0) == 0 && !cfg_.test_hooks)
        throw InvalidInput("params: unknown parameter '" + it.key() + "' (GET /v1/info lists them)", "params." + it.key());
  r.options.validate.max_faces = std::min(r.options.validate.max_faces, cfg_.max_faces);
  const long long max_f = r.options.validate.max_faces;
  // Each face is at least one triangle: a raw count above the limit is too large already.
  if (static_cast<long long>(r.mesh.F.size()) > max_f)
    throw TooLarge("request: " + std::to_string(r.mesh.F.size()) + " faces exceed the limit of " + std::to_string(max_f), "faces");
  if (static_cast<long long>(r.mesh.V.size()) > 3 * max_f + 3)
    throw TooLarge("request: " + std::to_string(r.mesh.V.size()) + " vertices exceed the limit of " +
                       std::to_string(3 * max_f + 3), "vertices");
  request_log().faces_in = static_cast<int>(r.mesh.F.size());
}

PipelineRunner::TestHooks PipelineRunner::test_hooks(const api::RemeshRequest& r) {
  TestHooks h;
  if (cfg_.test_hooks && r.request_params.contains("_test_sleep_ms")) {
    const auto& v = r.request_params.at("_test_sleep_ms");
    h.sleep_ms = v.is_number() ? v.get<double>() : std::atof(v.is_string() ? v.get<std::string>().c_str() : "0");
  }
  // A plain std::runtime_error, as a bug in a stage would throw (reliability tests: 500 with an id).
  if (cfg_.test_hooks && r.request_params.contains("_test_fail_stage")) {
    const auto& v = r.request_params.at("_test_fail_stage");
    std::string stage = v.is_string() ? v.get<std::string>() : v.dump();
    h.progress = [stage](const std::string& name, double) {
      if (name == stage) throw std::runtime_error("test hook: failure injected into stage " + name);
    };
  }
  std::lock_guard<std::mutex> lock(hook_mutex_);
  h.hook = test_hook_;
  return h;
}

PipelineRunner::Submission PipelineRunner::submit_request(api::RemeshRequest&& request, Reservation& parse_mem,
                                                         ProgressCallback progress) {
  apply_limits(request);
  const double timeout = request.timeout_s > 0 ? std::min(request.timeout_s, cfg_.timeout_s) : cfg_.timeout_s;
  const TestHooks hooks = test_hooks(request);
  auto job = std::make_shared<Job>();
  job->request = std::move(request);
  // The answer holds every variant: together they stay within the server's output limit.
  job->request.options.max_output_faces = std::max(1, cfg_.max_output_faces / job->request.variants);
  job->progress = std::move(progress);
  // The job holds its pipeline's estimate (which includes its mesh) until it ends, even after
  // a 504: a cancelled stage still holds its memory until it notices.
  parse_mem.resize(0);
  job->memory = std::make_unique<Reservation>(budget_);
  if (const size_t est = pipeline_estimate(job->request); !job->memory->resize(est)) {
    metrics_.rejected("memory");
    Failure f = over_budget(budget_, est);
    f.close = false;
    return {nullptr, std::move(f)};
  }
  if (auto f = submit(job, hooks)) return {nullptr, std::move(*f)};
  return {std::move(job), Failure(), timeout};
}

std::optional<Failure> PipelineRunner::submit(const std::shared_ptr<Job>& job, const TestHooks& hooks) {
  {
    std::lock_guard<std::mutex> lock(jobs_mutex_);
    job_tokens_.insert(&job->token);
  }
  if (pool_.try_submit([this, job, hooks] { execute(*job, hooks); }, &job->ticket)) return std::nullopt;
  {
    std::lock_guard<std::mutex> lock(jobs_mutex_);
    job_tokens_.erase(&job->token);
  }
  metrics_.rejected("queue_full");
  return Failure(ErrorCode::Busy,
                 "server: all " + std::to_string(pool_.workers()) + " workers busy and " +
                     std::to_string(pool_.capacity()) + " jobs queued; retry later")
      .retry_later();
}

// On the worker.
void PipelineRunner::execute(Job& job, const TestHooks& hooks) {
  job.started = Clock::now();
  job.running = true;
  // The stream hears a stage start before the failure hook throws in it.
  ProgressCallback progress = job.progress;
  if (hooks.progress)
    progress = [&job, &hooks](const std::string& stage, double f) {
      if (job.progress) job.progress(stage, f);
      hooks.progress(stage, f);
    };
  try {
    check_cancel(&job.token, "server");
    if (hooks.hook) hooks.hook(job.token);
    for (auto until = Clock::now() + std::chrono::microseconds(static_cast<long long>(hooks.sleep_ms * 1000));
         Clock::now() < until;) {
      check_cancel(&job.token, "server");
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    auto r = run_pipeline(job.request.mesh, job.request.options, progress, &job.token);
    // Layout alternatives run one after the other under the same token: the deadline covers all.
    std::vector<PipelineResult> more;
    for (int i = 1; i < job.request.variants; ++i) {
      PipelineOptions variant = job.request.options;
      variant.variant += i;
      more.push_back(run_pipeline(job.request.mesh, variant, progress, &job.token));
    }
    flag_repeated_layouts(r, more, job.request.options.variant);
    std::lock_guard<std::mutex> lock(job.mutex);
    job.result = std::move(r);
    job.more = std::move(more);
  } catch (...) {
    std::lock_guard<std::mutex> lock(job.mutex);
    job.error = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> lock(jobs_mutex_);
    job_tokens_.erase(&job.token);
  }
  job.memory.reset();
  std::lock_guard<std::mutex> lock(job.mutex);
  job.finished = Clock::now();
  job.done = true;
  job.cv.notify_all();
}

// Every stage checks the token at least every few tens of milliseconds, but one sparse
// factorisation (parametrization, planarization) of a big mesh cannot be interrupted: a job
// still running after the grace gives its worker up (it keeps its memory reservation until
// it ends), so a cancelled request never holds a worker for more than about a second.
void PipelineRunner::cancel(Job& job) {
  job.token.cancel();
  pool_.abandon_after(job.ticket, kCancelGrace);
}

// On the connection thread until the job is done; a failure when the deadline passes or the
// client goes first (the job is then cancelled and left to end on its worker).
std::optional<Failure> PipelineRunner::wait(Job& job, double timeout, const std::function<bool()>& client_there) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
  std::unique_lock<std::mutex> lock(job.mutex);
  while (!job.done) {
    job.cv.wait_for(lock, std::chrono::milliseconds(25));
    if (job.done) break;
    if (Clock::now() >= deadline) {
      cancel(job);
      metrics_.cancelled("timeout");
      std::ostringstream m;
      m << "server: the request took longer than " << timeout << " s and was cancelled";
      return Failure(ErrorCode::Timeout, m.str(), "params.timeout_s");
    }
    lock.unlock();
    const bool there = client_there();
    lock.lock();
    if (!there) {
      cancel(job);
      metrics_.cancelled("disconnect");
      // 499 (nginx's "client closed request"), not the code's 504: nobody waits for this answer.
      return Failure(499, api::wire_name(ErrorCode::Cancelled), "server: client closed the connection").close_connection();
    }
  }
  return std::nullopt;
}

PipelineRunner::Outcome PipelineRunner::collect(Job& job) {
  std::lock_guard<std::mutex> lock(job.mutex);
  Outcome out;
  if (job.result) {
    out.result = std::move(job.result);
    out.more = std::move(job.more);
    out.seed = job.request.options.variant;
    for (auto& t : out.result->times) metrics_.stage(t.stage, t.seconds);
    for (const auto& r : out.more)
      for (auto& t : r.times) metrics_.stage(t.stage, t.seconds);
    RequestLog& log = request_log();
    log.faces_out = out.result->mesh.num_faces();
    log.queue_s = std::chrono::duration<double>(job.started - job.submitted).count();
    log.pipeline_s = std::chrono::duration<double>(job.finished - job.started).count();
    return out;
  }
  try {
    std::rethrow_exception(job.error);
  } catch (const Error& e) {
    out.failure = failure_from(e);
  } catch (const std::bad_alloc&) {
    out.failure = Failure(ErrorCode::Internal, "out of memory");
  } catch (const std::exception& e) {
    out.failure = Failure(ErrorCode::Internal, std::string("pipeline: ") + e.what());
  } catch (...) {
    out.failure = Failure(ErrorCode::Internal, "pipeline: unknown exception");
  }
  return out;
}

}  // namespace dupin::server
