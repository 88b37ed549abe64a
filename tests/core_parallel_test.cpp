// parallel_for: every item once, chunks cut by the grain alone, the caller's progress hook on the
// caller's thread only, the first failure rethrown, nested loops serial, helpers only while the
// planned cores are not all busy, and a forked child that loops on its own.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/parallel.h"

using namespace dupin;

namespace {

// Plans for two cores (whatever the machine has) for one test, then restores the setting.
struct TwoCores {
  int before = parallel_cores();
  TwoCores() { set_parallel_cores(2); }
  ~TwoCores() { set_parallel_cores(before); }
};

// The threads that ran the chunks of a loop of `chunks` chunks that each wait a little, so that
// a free helper has time to take some.
std::set<std::thread::id> threads_of_loop(int chunks) {
  std::mutex m;
  std::set<std::thread::id> ids;
  parallel_for(chunks, 1, [&](int, int, int) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const std::lock_guard<std::mutex> lock(m);
    ids.insert(std::this_thread::get_id());
  });
  return ids;
}

}  // namespace

TEST(Parallel, EveryItemOnceInChunksOfTheGrain) {
  TwoCores two;
  for (int n : {0, 1, 7, 1000, 1025}) {
    std::vector<std::atomic<int>> seen(static_cast<size_t>(n));
    std::vector<std::pair<int, int>> ranges(size_t(parallel_chunks(n, 64)), {-1, -1});
    parallel_for(n, 64, [&](int chunk, int begin, int end) {
      ranges[size_t(chunk)] = {begin, end};
      for (int i = begin; i < end; ++i) seen[size_t(i)].fetch_add(1);
    });
    for (int i = 0; i < n; ++i) EXPECT_EQ(seen[size_t(i)].load(), 1) << "n " << n << " item " << i;
    for (size_t c = 0; c < ranges.size(); ++c) {
      EXPECT_EQ(ranges[c].first, int(c) * 64) << "n " << n;
      EXPECT_EQ(ranges[c].second, std::min(n, int(c + 1) * 64)) << "n " << n;
    }
  }
  EXPECT_EQ(parallel_chunks(1025, 64), 17);
  EXPECT_EQ(parallel_chunks(0, 64), 0);
}

TEST(Parallel, AHelperTakesChunksWhenACoreIsFree) {
  TwoCores two;
  const ParallelScope scope;  // this thread: one of the two cores
  EXPECT_EQ(threads_of_loop(200).size(), 2u);
}

TEST(Parallel, OneThreadWhenCappedOrWhenEveryCoreIsBusy) {
  TwoCores two;
  {
    const ParallelScope serial(1);
    EXPECT_EQ(threads_of_loop(100).size(), 1u);
  }
  // Another run holds the second core: this one stays on its own thread.
  std::atomic<bool> started{false}, release{false};
  std::thread other([&] {
    const ParallelScope scope;
    started = true;
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  {
    const ParallelScope scope;
    EXPECT_EQ(threads_of_loop(100).size(), 1u);
  }
  release = true;
  other.join();
}

TEST(Parallel, ProgressOnTheCallersThreadOnly) {
  TwoCores two;
  const ParallelScope scope;
  const auto caller = std::this_thread::get_id();
  std::vector<double> fractions;
  bool elsewhere = false;
  parallel_for(
      100, 1, [&](int, int, int) { std::this_thread::sleep_for(std::chrono::microseconds(200)); },
      [&](double done) {
        elsewhere = elsewhere || std::this_thread::get_id() != caller;
        fractions.push_back(done);
      });
  EXPECT_FALSE(elsewhere);
  ASSERT_FALSE(fractions.empty());
  for (size_t i = 1; i < fractions.size(); ++i) EXPECT_GT(fractions[i], fractions[i - 1]);
  EXPECT_LE(fractions.back(), 1.0);
}

TEST(Parallel, AFailureIsRethrownAfterTheRunningChunks) {
  TwoCores two;
  const ParallelScope scope;
  std::atomic<int> running{0};
  EXPECT_THROW(parallel_for(1000, 1,
                            [&](int chunk, int, int) {
                              ++running;
                              std::this_thread::sleep_for(std::chrono::microseconds(100));
                              --running;
                              if (chunk == 10) throw std::runtime_error("chunk 10");
                            }),
               std::runtime_error);
  EXPECT_EQ(running.load(), 0) << "a chunk was still running after the loop returned";
}

TEST(Parallel, ALoopInsideAChunkRunsOnThatChunksThread) {
  TwoCores two;
  const ParallelScope scope;
  std::atomic<bool> mixed{false};
  parallel_for(8, 1, [&](int, int, int) {
    const auto outer = std::this_thread::get_id();
    parallel_for(50, 1, [&](int, int, int) {
      if (std::this_thread::get_id() != outer) mixed = true;
    });
  });
  EXPECT_FALSE(mixed);
}

TEST(Parallel, AForkedChildLoopsOnItsOwn) {
  TwoCores two;
  const ParallelScope scope;
  threads_of_loop(50);  // the pool exists in the parent
  const pid_t pid = fork();
  if (pid == 0) {
    std::atomic<int> sum{0};
    parallel_for(1000, 10, [&](int, int begin, int end) {
      for (int i = begin; i < end; ++i) sum += i;
    });
    _exit(sum == 999 * 1000 / 2 ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "the child hung or crashed";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(Parallel, AFailingProgressHookIsRethrownOnceTheHelpersAreDone) {
  TwoCores two;
  const ParallelScope scope;
  std::atomic<int> running{0};
  EXPECT_THROW(parallel_for(
                   200, 1,
                   [&](int, int, int) {
                     ++running;
                     std::this_thread::sleep_for(std::chrono::microseconds(200));
                     --running;
                   },
                   [](double done) {
                     if (done > 0.1) throw std::runtime_error("cancelled");
                   }),
               std::runtime_error);
  EXPECT_EQ(running.load(), 0) << "a chunk was still running after the loop returned";
}

// Several failing chunks: the lowest one's exception, whichever thread failed first, as a
// serial loop would report it.
TEST(Parallel, TheLowestFailingChunksExceptionWins) {
  TwoCores two;
  const ParallelScope scope;
  for (int round = 0; round < 20; ++round) {
    try {
      parallel_for(64, 1, [&](int chunk, int, int) {
        // Chunk 5 fails late, chunks 6 and up at once: a helper usually fails first.
        if (chunk == 5) std::this_thread::sleep_for(std::chrono::milliseconds(3));
        if (chunk >= 5) throw std::runtime_error("chunk " + std::to_string(chunk));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "chunk 5") << "round " << round;
    }
  }
}
