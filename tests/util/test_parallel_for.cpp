// ParallelFor: every iteration once, on the threads it was given, and errors reach the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <phri/util/error.hpp>
#include <phri/util/parallel_for.hpp>

namespace phri {
namespace {

TEST(ParallelFor, RunsEveryIterationExactlyOnceOnItsThreadsRunAfterRun) {
  ParallelFor pool(3);
  ASSERT_EQ(pool.threads(), 3);
  for (int count : {0, 1, 2, 7, 40, 1000}) {
    std::vector<std::atomic<int>> runs(count);
    std::vector<int> thread_of(count, -1);
    pool.run(count, [&](int thread, int i) {
      ++runs[i];
      thread_of[i] = thread;
    });
    for (int i = 0; i < count; ++i) {
      EXPECT_EQ(runs[i].load(), 1) << "iteration " << i << " of " << count;
      EXPECT_GE(thread_of[i], 0);
      EXPECT_LT(thread_of[i], 3);
    }
  }
}

TEST(ParallelFor, IterationsRunAtTheSameTimeOnTwoThreads) {
  // The first iteration to start waits (bounded) for another to start beside it: only a
  // second thread can start one while it waits.
  ParallelFor pool(2);
  std::atomic<int> inside{0};
  std::atomic<bool> met{false};
  pool.run(2, [&](int, int) {
    ++inside;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (inside.load() < 2 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    if (inside.load() == 2) met = true;
  });
  EXPECT_TRUE(met.load()) << "the two iterations never ran at the same time";
}

TEST(ParallelFor, AnExceptionInAnIterationReachesTheCallerAndThePoolStaysUsable) {
  ParallelFor pool(2);
  EXPECT_THROW(pool.run(100,
                        [](int, int i) {
                          if (i == 37) throw std::runtime_error("iteration 37");
                        }),
               std::runtime_error);
  std::atomic<int> total{0};
  pool.run(100, [&](int, int i) { total += i; });
  EXPECT_EQ(total.load(), 4950);
}

TEST(ParallelFor, OneThreadRunsOnTheCallerAndZeroThreadsIsRefused) {
  ParallelFor pool(1);
  std::vector<int> order;
  pool.run(5, [&](int thread, int i) {
    EXPECT_EQ(thread, 0);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_THROW(ParallelFor(0), PreconditionError);
}

}  // namespace
}  // namespace phri
