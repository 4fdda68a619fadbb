#include "experiments/run/env_memory.h"

#include <gtest/gtest.h>
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/errors.h"
#include "envs/drone_vec_env.h"
#include "experiments/config/env_setup.h"

namespace airpilot {
namespace {

size_t HeapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;  // in arena chunks + in mmapped chunks
}

// The estimate is what making a VecEnv really takes per env, not a guess: within -10 % / +25 %
// of the heap that 64 envs take (so 500000 envs are refused for what they would cost).
TEST(EnvMemoryTest, TheEstimatePerEnvIsWhatAVecEnvTakes) {
  EnvConfig config;
  const std::shared_ptr<const QuadrotorModel> model = LoadModel(config);
  const EnvMemoryEstimate e = EstimateEnvMemory(*model, config);
  EXPECT_GT(e.mjdata_bytes, 10000u);  // the mjData dominates
  EXPECT_GT(e.own_bytes, sizeof(DroneEnv));
  config.vec_env.num_envs = 64;
  const size_t before = HeapInUse();
  auto vec = std::make_unique<DroneVecEnv>(model, config);
  const double measured = static_cast<double>(HeapInUse() - before) / 64;
  // A sanitizer's allocator keeps no statistics in glibc's mallinfo2.
  if (measured < 1000) GTEST_SKIP() << "no heap statistics from this allocator";
  EXPECT_GT(static_cast<double>(e.per_env_bytes()), 0.9 * measured) << measured;
  EXPECT_LT(static_cast<double>(e.per_env_bytes()), 1.25 * measured) << measured;
}

TEST(EnvMemoryTest, TooManyEnvsAreRefusedWithTheEstimateBeforeAnyIsMade) {
  EnvConfig config;
  const std::shared_ptr<const QuadrotorModel> model = LoadModel(config);
  const AvailableMemory gib{size_t{1} << 30, "a test's limit"};
  CheckVecEnvMemory(*model, config, 8, gib);  // fits
  try {
    CheckVecEnvMemory(*model, config, 500000, gib);
    FAIL() << "500000 envs fit in 1 GiB";
  } catch (const airpilot::BadInputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vec_env.num_envs = 500000"), std::string::npos) << m;
    EXPECT_NE(m.find("KiB per env: MuJoCo's mjData "), std::string::npos) << m;
    EXPECT_NE(m.find("GiB ("), std::string::npos) << m;
    EXPECT_NE(m.find("more than the 1.0 GiB this process may still take (a test's limit)"),
              std::string::npos)
        << m;
  }
}

// `ulimit -v` counts: the address-space limit less what the process maps already (256 MiB
// above what is mapped, so that the process itself can still allocate meanwhile).
TEST(EnvMemoryTest, TheAvailableMemoryHonoursTheAddressSpaceLimit) {
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &old), 0);
  if (old.rlim_cur != RLIM_INFINITY) GTEST_SKIP() << "an address-space limit is set already";
  std::ifstream statm("/proc/self/statm");
  size_t pages = 0;
  ASSERT_TRUE(statm >> pages);
  const size_t mapped = pages * static_cast<size_t>(sysconf(_SC_PAGESIZE));
  rlimit tight = old;
  tight.rlim_cur = mapped + (size_t{256} << 20);
  ASSERT_EQ(setrlimit(RLIMIT_AS, &tight), 0);
  const AvailableMemory limited = AvailableMemoryNow();
  ASSERT_EQ(setrlimit(RLIMIT_AS, &old), 0);
  EXPECT_LE(limited.bytes, size_t{256} << 20);
  EXPECT_GT(limited.bytes, size_t{128} << 20);
  EXPECT_NE(limited.source.find("ulimit -v"), std::string::npos) << limited.source;
}

}  // namespace
}  // namespace airpilot
