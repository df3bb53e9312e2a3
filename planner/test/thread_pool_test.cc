#include "planner/thread_pool.h"

#include <atomic>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace sigmaplan {
namespace {

TEST(ThreadPool, EveryIndexRunsExactlyOnceOverManyRounds) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.threads(), 3);
  for (int round = 0; round < 200; ++round) {
    const int count = round % 17;
    std::vector<std::atomic<int>> hits(count);
    pool.ParallelFor(count, [&](int i) { hits[i].fetch_add(1); });
    for (int i = 0; i < count; ++i) ASSERT_EQ(hits[i].load(), 1) << "round " << round;
  }
}

TEST(ThreadPool, SingleThreadRunsInline) {
  ThreadPool pool(1);
  int sum = 0;
  pool.ParallelFor(5, [&](int i) { sum += i; });
  EXPECT_EQ(sum, 10);
}

TEST(ThreadPool, RejectsZeroThreads) {
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
}

}  // namespace
}  // namespace sigmaplan
