// The worker pool: bounded queue, and cancelled jobs stuck in an uninterruptible step give
// their worker up after the grace time instead of holding it until they return.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "worker_pool.h"

using namespace std::chrono_literals;
using dupin::server::WorkerPool;

namespace {
// Waits (up to `limit`) for `done`; true when it happened.
bool wait_for(const std::atomic<bool>& done, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!done && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
  return done;
}
}  // namespace

TEST(WorkerPool, FullPoolRefusesTheNextJob) {
  std::atomic<bool> release{false}, ran{false};  // before the pool: its jobs read them to the end
  WorkerPool pool(1, 0);
  ASSERT_TRUE(pool.try_submit([&] { while (!release) std::this_thread::sleep_for(1ms); }));
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(pool.busy(), 1);
  EXPECT_FALSE(pool.try_submit([&] { ran = true; }));
  release = true;
}

TEST(WorkerPool, AStuckCancelledJobGivesItsWorkerUpAfterTheGrace) {
  // Before the pool: its jobs read them to the end.
  std::atomic<bool> release{false}, stuck_done{false}, next_done{false};
  WorkerPool pool(1, 0);
  WorkerPool::Ticket ticket = 0;
  // Ignores its cancel until released, like a stage inside one long factorisation (no sleep of
  // a set length: on a loaded machine the test must not depend on how fast the pool reacts).
  ASSERT_TRUE(pool.try_submit(
      [&] {
        while (!release) std::this_thread::sleep_for(1ms);
        stuck_done = true;
      },
      &ticket));
  std::this_thread::sleep_for(50ms);
  pool.abandon_after(ticket, 200ms);
  // The slot is freed while the job is still stuck. How soon is not asserted: a loaded machine
  // delays the supervisor (the grace itself is pinned by the next test).
  const auto t0 = std::chrono::steady_clock::now();
  while (pool.busy() > 0 && std::chrono::steady_clock::now() - t0 < 20s) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(pool.busy(), 0);
  EXPECT_EQ(pool.retiring(), 1);
  ASSERT_TRUE(pool.try_submit([&] { next_done = true; }));
  EXPECT_TRUE(wait_for(next_done, 20000ms));
  EXPECT_FALSE(stuck_done) << "the next job waited for the abandoned one";
  release = true;
  EXPECT_TRUE(wait_for(stuck_done, 20000ms));
  const auto t1 = std::chrono::steady_clock::now();
  while (pool.retiring() > 0 && std::chrono::steady_clock::now() - t1 < 20s) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(pool.retiring(), 0);
}

TEST(WorkerPool, AJobThatReturnsWithinTheGraceKeepsItsWorker) {
  WorkerPool pool(1, 0);
  WorkerPool::Ticket ticket = 0;
  ASSERT_TRUE(pool.try_submit([] { std::this_thread::sleep_for(100ms); }, &ticket));
  std::this_thread::sleep_for(20ms);
  pool.abandon_after(ticket, 500ms);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(pool.retiring(), 0);
  EXPECT_EQ(pool.busy(), 0);
}

TEST(WorkerPool, RetiringThreadsAreBounded) {
  std::atomic<int> finished{0};
  WorkerPool pool(1, 0, 1);
  WorkerPool::Ticket a = 0, b = 0;
  ASSERT_TRUE(pool.try_submit([&] { std::this_thread::sleep_for(800ms); ++finished; }, &a));
  std::this_thread::sleep_for(30ms);
  pool.abandon_after(a, 10ms);
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(pool.try_submit([&] { std::this_thread::sleep_for(800ms); ++finished; }, &b));
  std::this_thread::sleep_for(30ms);
  pool.abandon_after(b, 10ms);
  std::this_thread::sleep_for(200ms);
  // One thread may retire at a time: the second stuck job keeps its worker.
  EXPECT_EQ(pool.retiring(), 1);
  EXPECT_EQ(pool.busy(), 1);
}
