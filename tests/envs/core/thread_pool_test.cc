#include "envs/core/thread_pool.h"

#include <gtest/gtest.h>

#include <vector>

namespace airpilot::core {
namespace {

TEST(ThreadPoolTest, RunsEveryItemOnceWhateverTheThreadCount) {
  for (int threads = 1; threads <= 4; ++threads) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int n : {0, 1, 3, 17}) {
      std::vector<int> hits(n, 0);
      const std::function<void(int)> fn = [&](int i) { ++hits[i]; };
      pool.ParallelFor(n, fn);
      for (int i = 0; i < n; ++i) EXPECT_EQ(hits[i], 1) << threads << " " << n << " " << i;
    }
  }
}

}  // namespace
}  // namespace airpilot::core
