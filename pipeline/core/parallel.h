// Parallel loops inside one request, on the cores the process leaves idle.
//
// One process-wide pool of helper threads (one fewer than the cores) serves every request. A
// loop takes helpers only while the cores are not all busy: every thread inside a ParallelScope
// (a pipeline run; the server's workers each run one) counts as busy, so two requests on a
// 2-core machine run serially side by side and one request alone uses both cores. Nothing is
// ever oversubscribed.
//
// Deterministic: a loop is cut into chunks by `grain` alone, never by the number of threads, and
// per-chunk results are combined by the caller in chunk order, so the output is the same bits
// with 1 and N threads.
#pragma once
#include <functional>

namespace dupin {

//! The cores the pool plans for (default: std::thread::hardware_concurrency, at least 1).
int parallel_cores();
//! Sets the cores the pool plans for (≥ 1); takes effect for loops started afterwards.
void set_parallel_cores(int cores);

//! Marks the calling thread busy with pipeline work for its lifetime and caps the threads its
//! loops use (`max_threads` ≥ 1; 0: as many as are free). Scopes nest (the innermost cap holds).
class ParallelScope {
 public:
  explicit ParallelScope(int max_threads = 0);
  ~ParallelScope();
  ParallelScope(const ParallelScope&) = delete;
  ParallelScope& operator=(const ParallelScope&) = delete;

 private:
  int previous_cap_;
  bool counted_;
};

//! Number of chunks parallel_for cuts [0, n) into (grain ≥ 1).
int parallel_chunks(int n, int grain);

//! body(chunk, begin, end) for every chunk [begin, end) of [0, n) (grain items each, the last
//! shorter), on the calling thread and on free helpers, in any order; returns when all are
//! done. `between`, when given, runs on the calling thread only, between its chunks, with the
//! fraction of chunks finished (for progress callbacks that must stay on one thread). When chunks
//! throw, the exception of the lowest of them (the one a serial loop would have met first) is
//! rethrown here once the running chunks have finished; chunks not yet started are skipped. A
//! loop inside a chunk runs serially.
void parallel_for(int n, int grain, const std::function<void(int chunk, int begin, int end)>& body,
                  const std::function<void(double done)>& between = {});

}  // namespace dupin
