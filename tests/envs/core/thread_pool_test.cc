#include "envs/core/thread_pool.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <stdexcept>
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

// A MuJoCo error thrown on a worker (MuJoCoError from mj_step) must reach the caller, not end
// the process in std::terminate; the pool works on afterwards.
TEST(ThreadPoolTest, AnItemsExceptionIsRethrownOnTheCallerAndThePoolWorksOn) {
  for (int threads = 1; threads <= 3; ++threads) {
    ThreadPool pool(threads);
    for (int thrower : {0, 7, 16}) {
      std::atomic<int> ran{0};
      const std::function<void(int)> fn = [&](int i) {
        ++ran;
        if (i == thrower) throw std::runtime_error("item " + std::to_string(i));
      };
      try {
        pool.ParallelFor(17, fn);
        ADD_FAILURE() << "no exception, " << threads << " threads";
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "item " + std::to_string(thrower));
      }
      EXPECT_GE(ran.load(), 1);
      EXPECT_LE(ran.load(), 17);
      std::vector<int> hits(17, 0);
      pool.ParallelFor(17, [&](int i) { ++hits[i]; });
      EXPECT_EQ(hits, std::vector<int>(17, 1)) << threads << " threads";
    }
  }
}

// fork() copies the calling thread only: a pool made before it had no workers in the child and
// hung there on its next ParallelFor. The child (killed by SIGALRM if it hangs, a failure here)
// must run every item, and the parent's pool must go on as before.
TEST(ThreadPoolTest, AChildAfterForkRunsEveryItemOnNewWorkers) {
  ThreadPool pool(3);
  std::vector<int> hits(17, 0);
  pool.ParallelFor(17, [&](int i) { ++hits[i]; });
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    alarm(120);  // a hang ends the child with a signal
    bool ok = true;
    for (int round = 0; round < 3; ++round) {
      std::vector<int> child_hits(17, 0);
      pool.ParallelFor(17, [&](int i) { ++child_hits[i]; });
      ok = ok && child_hits == std::vector<int>(17, 1) && pool.threads() == 3;
    }
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status)) << "the child ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 0);
  pool.ParallelFor(17, [&](int i) { ++hits[i]; });
  EXPECT_EQ(hits, std::vector<int>(17, 2));
}

}  // namespace
}  // namespace airpilot::core
