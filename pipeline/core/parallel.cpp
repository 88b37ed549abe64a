// The shared helper pool behind parallel_for (see parallel.h).
#include "core/parallel.h"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace dupin {
namespace {

int default_cores() { return std::max(1, int(std::thread::hardware_concurrency())); }

std::atomic<int> g_cores{default_cores()};
std::atomic<int> g_busy{0};  // threads doing pipeline work: scoped callers and running helpers

thread_local int t_cap = 0;          // the innermost scope's thread cap (0: none)
thread_local int t_scopes = 0;       // scopes open on this thread
thread_local bool t_in_chunk = false;  // inside a chunk: nested loops run serially

// One loop's shared state: chunks are claimed by an atomic counter.
struct Loop {
  const std::function<void(int, int, int)>* body = nullptr;
  int n = 0, grain = 1, chunks = 0;
  std::atomic<int> next{0}, finished{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::condition_variable helpers_done;
  int helpers_running = 0;  // guarded by mutex
  // The failure of the lowest failing chunk, guarded by mutex. Chunks are claimed in order, so
  // every chunk below it has run: it is the failure a serial loop would have met first.
  std::exception_ptr error;
  int error_chunk = 0;

  void fail(int chunk) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!error || chunk < error_chunk) error = std::current_exception(), error_chunk = chunk;
    failed.store(true);
  }

  // Claims and runs chunks until none is left (or one failed); returns how many it ran.
  int run_chunks(const std::function<void(double)>* between) {
    int ran = 0;
    const bool outer = t_in_chunk;
    t_in_chunk = true;
    for (int c; !failed.load(std::memory_order_relaxed) && (c = next.fetch_add(1)) < chunks;) {
      try {
        const int begin = c * grain;
        (*body)(c, begin, std::min(n, begin + grain));
      } catch (...) {
        fail(c);
      }
      ++ran;
      const int done = finished.fetch_add(1) + 1;
      if (between && *between) {
        t_in_chunk = outer;
        try {
          (*between)(double(done) / chunks);
        } catch (...) {  // kept for the caller: the helpers still use the loop
          fail(c);
        }
        t_in_chunk = true;
      }
    }
    t_in_chunk = outer;
    return ran;
  }
};

class Pool {
 public:
  //! Starts threads until there are `threads` (never fewer than before).
  void grow(int threads) {
    const std::lock_guard<std::mutex> lock(mutex_);
    while (int(threads_.size()) < threads) threads_.emplace_back([this] { work(); });
    size_.store(int(threads_.size()));
  }
  ~Pool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }
  int size() const { return size_.load(); }
  void post(const std::shared_ptr<Loop>& loop, int helpers) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (int i = 0; i < helpers; ++i) queue_.push_back(loop);
    }
    if (helpers == 1) wake_.notify_one();
    else wake_.notify_all();
  }

 private:
  void work() {
    for (;;) {
      std::shared_ptr<Loop> loop;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
        if (queue_.empty()) return;  // stopping
        loop = std::move(queue_.front());
        queue_.pop_front();
      }
      loop->run_chunks(nullptr);
      g_busy.fetch_sub(1);
      const std::lock_guard<std::mutex> lock(loop->mutex);
      if (--loop->helpers_running == 0) loop->helpers_done.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<Loop>> queue_;
  std::vector<std::thread> threads_;
  std::atomic<int> size_{0};
  bool stop_ = false;
};

std::mutex g_pool_mutex;
// Made by the first loop that takes a helper; joined at exit.
std::unique_ptr<Pool> g_pool;

// A forked child has only the forking thread: it starts over with no pool (the parent's is
// leaked: its threads do not exist here, there is nothing to join) and only that thread busy.
void reset_after_fork() {
  new (&g_pool_mutex) std::mutex();
  (void)g_pool.release();
  g_busy.store(t_scopes > 0 ? 1 : 0);
}

// The pool, with a helper for every planned core but the caller's (more when the plan grew).
Pool& pool() {
  const std::lock_guard<std::mutex> lock(g_pool_mutex);
  if (!g_pool) {
    static const bool registered = pthread_atfork(nullptr, nullptr, reset_after_fork) == 0;
    (void)registered;
    g_pool = std::make_unique<Pool>();
  }
  if (g_pool->size() < g_cores.load() - 1) g_pool->grow(g_cores.load() - 1);
  return *g_pool;
}

// Helpers this loop may take now (reserved in g_busy), at most `wanted`.
int reserve_helpers(int wanted) {
  int busy = g_busy.load();
  for (;;) {
    const int take = std::min(wanted, g_cores.load() - busy);
    if (take <= 0) return 0;
    if (g_busy.compare_exchange_weak(busy, busy + take)) return take;
  }
}

}  // namespace

int parallel_cores() { return g_cores.load(); }

void set_parallel_cores(int cores) { g_cores.store(std::max(1, cores)); }

ParallelScope::ParallelScope(int max_threads) : previous_cap_(t_cap), counted_(t_scopes == 0) {
  if (max_threads > 0) t_cap = max_threads;
  if (counted_) g_busy.fetch_add(1);
  ++t_scopes;
}

ParallelScope::~ParallelScope() {
  --t_scopes;
  if (counted_) g_busy.fetch_sub(1);
  t_cap = previous_cap_;
}

int parallel_chunks(int n, int grain) { return n <= 0 ? 0 : (n + std::max(1, grain) - 1) / std::max(1, grain); }

void parallel_for(int n, int grain, const std::function<void(int, int, int)>& body,
                  const std::function<void(double)>& between) {
  grain = std::max(1, grain);
  auto loop = std::make_shared<Loop>();
  loop->body = &body;
  loop->n = n;
  loop->grain = grain;
  loop->chunks = parallel_chunks(n, grain);
  if (loop->chunks == 0) return;
  // An unscoped caller counts as busy for the loop's length.
  const bool unscoped = t_scopes == 0;
  if (unscoped) g_busy.fetch_add(1);
  int wanted = loop->chunks - 1;
  if (t_cap > 0) wanted = std::min(wanted, t_cap - 1);
  if (t_in_chunk || g_cores.load() <= 1) wanted = 0;
  int helpers = wanted > 0 ? reserve_helpers(wanted) : 0;
  if (helpers > 0) {
    Pool& p = pool();
    if (helpers > p.size()) g_busy.fetch_sub(helpers - p.size()), helpers = p.size();
  }
  if (helpers > 0) {
    loop->helpers_running = helpers;
    pool().post(loop, helpers);
  }
  loop->run_chunks(&between);
  if (helpers > 0) {
    std::unique_lock<std::mutex> lock(loop->mutex);
    loop->helpers_done.wait(lock, [&] { return loop->helpers_running == 0; });
  }
  if (unscoped) g_busy.fetch_sub(1);
  if (loop->error) std::rethrow_exception(loop->error);
}

}  // namespace dupin
