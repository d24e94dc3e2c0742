#include "apmap/core/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace apmap {
namespace {

TEST(ParallelFor, CallsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 7}) {
    std::vector<std::atomic<int>> calls(1000);
    ParallelFor(calls.size(), threads, [&](std::size_t k) { ++calls[k]; });
    for (std::size_t k = 0; k < calls.size(); ++k) ASSERT_EQ(calls[k].load(), 1) << k;
  }
  int none = 0;
  ParallelFor(0, 4, [&](std::size_t) { ++none; });
  EXPECT_EQ(none, 0);
}

TEST(ThreadPool, ReusesHelpersAndRunsTheExitHook) {
  std::atomic<int> exits{0};
  std::atomic<long> sum{0};
  {
    ThreadPool pool(3, [&] { ++exits; });
    for (int run = 0; run < 5; ++run) {
      pool.Run(100, [&](std::size_t k) { sum += static_cast<long>(k); });
    }
    EXPECT_EQ(pool.started(), 3);  // helpers started once, at the first Run
  }
  EXPECT_EQ(sum.load(), 5 * 4950);
  EXPECT_EQ(exits.load(), 2);
}

// The first exception reaches the caller after every thread has stopped, and the pool can
// run again afterwards. With one thread the items after the throwing one are not run; with
// several, others may already have claimed them, so only the rethrow is checked there.
TEST(ThreadPool, RethrowsTheFirstExceptionOnTheCaller) {
  for (int threads : {1, 2}) {
    ThreadPool pool(threads);
    std::atomic<int> calls{0};
    EXPECT_THROW(pool.Run(10000,
                          [&](std::size_t k) {
                            ++calls;
                            if (k == 10) throw std::runtime_error("item 10");
                          }),
                 std::runtime_error);
    if (threads == 1) {
      EXPECT_EQ(calls.load(), 11);
    }
    std::atomic<int> after{0};
    pool.Run(50, [&](std::size_t) { ++after; });
    EXPECT_EQ(after.load(), 50);
  }
}

}  // namespace
}  // namespace apmap
