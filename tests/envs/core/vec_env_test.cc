#include "envs/core/vec_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "common/binary_io.h"
#include "common/errors.h"
#include "common/rng.h"
#include "tests/support/allocation_counter.h"

namespace airpilot::core {
namespace {

// A random walk: each step adds the action and a draw from the env's own stream; terminated past
// |x| > 3, truncated after `max_steps`. Small, but it has everything VecEnv must handle: a seed,
// both kinds of episode end, an info, and state to save.
class WalkEnv {
 public:
  struct Info {
    int steps = 0;
  };
  WalkEnv(int max_steps, uint64_t seed) : spec_(EnvSpec::Unbounded(2, 1, max_steps)), rng_(seed) {}

  const EnvSpec& spec() const { return spec_; }
  void Reset(float* observation) {
    x_ = rng_.Uniform(-1.0, 1.0);
    info_ = Info{};
    Observe(observation);
  }
  StepResult Step(const float* action, float* observation) {
    x_ += action[0] + rng_.Normal();
    ++info_.steps;
    StepResult r;
    r.reward = -x_ * x_;
    r.terminated = std::abs(x_) > 3.0;
    r.truncated = !r.terminated && info_.steps >= spec_.max_episode_steps;
    Observe(observation);
    return r;
  }
  const Info& info() const { return info_; }
  void WriteState(std::ostream& stream) const {
    BinaryWriter out(stream);
    out.Scalar(x_);
    out.Field(rng_);
    out.Pod(info_);
  }
  void ReadState(std::istream& stream) {
    BinaryReader in(stream);
    x_ = in.Scalar<double>("x");
    in.Field(rng_, "rng");
    in.Pod(info_, "info");
  }
  double x() const { return x_; }

 private:
  void Observe(float* observation) const {
    observation[0] = static_cast<float>(x_);
    observation[1] = static_cast<float>(info_.steps);
  }
  EnvSpec spec_;
  Rng rng_;
  double x_ = 0.0;
  Info info_;
};
static_assert(Env<WalkEnv>);

using WalkVec = VecEnv<WalkEnv>;

struct Trace {
  std::vector<float> obs, final_obs, rewards;
  std::vector<uint8_t> flags;
};

template <typename Vec>
void Record(const Vec& vec, Trace& t) {
  const auto append = [](std::vector<float>& v, const auto& m) {
    v.insert(v.end(), m.data(), m.data() + m.size());
  };
  append(t.obs, vec.observations());
  append(t.final_obs, vec.final_observations());
  append(t.rewards, vec.rewards());
  t.flags.insert(t.flags.end(), vec.terminated().begin(), vec.terminated().end());
  t.flags.insert(t.flags.end(), vec.truncated().begin(), vec.truncated().end());
}

template <typename Vec>
Trace Fly(Vec& vec, Rng& actions_rng, int steps) {
  BatchMatrix actions(vec.num_envs(), 1);
  Trace t;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < vec.num_envs(); ++i) {
      actions(i, 0) = static_cast<float>(actions_rng.Uniform(-0.5, 0.5));
    }
    vec.Step(actions);
    Record(vec, t);
  }
  return t;
}

TEST(VecEnvTest, EnvIIsSeededSeedPlusI) {
  WalkVec vec(VecEnvOptions{3, 1, 7}, 50);
  vec.Reset();
  for (int i = 0; i < 3; ++i) {
    WalkEnv single(50, 7 + i);
    float obs[2];
    single.Reset(obs);
    EXPECT_EQ(vec.observations()(i, 0), obs[0]) << i;
    EXPECT_EQ(vec.env(i).x(), single.x()) << i;
  }
  EXPECT_NE(vec.env(0).x(), vec.env(1).x());
  EXPECT_EQ(vec.spec().observation_size, 2);
  EXPECT_EQ(vec.spec().dtype, Dtype::kFloat32);
}

TEST(VecEnvTest, AutoResetKeepsTheFinalObservationAndSeparatesTheEnds) {
  WalkVec vec(VecEnvOptions{4, 1, 0}, 5);
  vec.Reset();
  BatchMatrix actions = BatchMatrix::Zero(4, 1);
  bool saw_truncation = false;
  for (int k = 0; k < 40; ++k) {
    std::vector<WalkEnv::Info> before;
    for (int i = 0; i < 4; ++i) before.push_back(vec.env(i).info());
    vec.Step(actions);
    for (int i = 0; i < 4; ++i) {
      const bool done = vec.terminated()[i] || vec.truncated()[i];
      EXPECT_FALSE(vec.terminated()[i] && vec.truncated()[i]);
      // The info is the finished step's, not the reset's.
      EXPECT_EQ(vec.infos()[i].steps, before[i].steps + 1);
      if (done) {
        // The final observation counts the episode's steps; the new one starts at 0.
        EXPECT_EQ(vec.final_observations()(i, 1), static_cast<float>(before[i].steps + 1));
        EXPECT_EQ(vec.observations()(i, 1), 0.0f);
        if (vec.truncated()[i]) {
          saw_truncation = true;
          EXPECT_EQ(vec.infos()[i].steps, 5);
        }
      } else {
        EXPECT_EQ(vec.observations()(i, 1), static_cast<float>(before[i].steps + 1));
      }
    }
  }
  EXPECT_TRUE(saw_truncation);
}

TEST(VecEnvTest, ResultsDoNotDependOnTheThreadCount) {
  Trace traces[3];
  for (int threads = 1; threads <= 3; ++threads) {
    WalkVec vec(VecEnvOptions{7, threads, 42}, 20);
    EXPECT_EQ(vec.threads(), threads);
    vec.Reset();
    Rng actions(3);
    traces[threads - 1] = Fly(vec, actions, 100);
  }
  for (int k = 1; k < 3; ++k) {
    EXPECT_EQ(traces[k].obs, traces[0].obs);
    EXPECT_EQ(traces[k].final_obs, traces[0].final_obs);
    EXPECT_EQ(traces[k].rewards, traces[0].rewards);
    EXPECT_EQ(traces[k].flags, traces[0].flags);
  }
}

// WalkEnv that steps up to three at once, and remembers how many it was stepped with.
class GroupWalkEnv : public WalkEnv {
 public:
  using WalkEnv::WalkEnv;
  static constexpr int kStepsTogether = 3;
  static void StepTogether(GroupWalkEnv* const* envs, const float* const* actions,
                           float* const* observations, StepResult* results, int n) {
    ASSERT_GE(n, 1);
    ASSERT_LE(n, kStepsTogether);
    for (int i = 0; i < n; ++i) {
      results[i] = envs[i]->Step(actions[i], observations[i]);
      envs[i]->last_group_ = n;
    }
  }
  int last_group() const { return last_group_; }

 private:
  int last_group_ = 0;
};
static_assert(StepsTogether<GroupWalkEnv>);
static_assert(!StepsTogether<WalkEnv>);

TEST(VecEnvTest, StepsInFixedGroupsThatLeaveEveryThreadWork) {
  // 7 envs: one thread takes groups of 3 (3 + 3 + 1), two threads too (7 / 2 = 3), four threads
  // groups of 1. Every grouping gives the trace of the plain WalkEnv.
  WalkVec plain(VecEnvOptions{7, 1, 42}, 20);
  EXPECT_EQ(plain.group_size(), 1);
  plain.Reset();
  Rng plain_actions(3);
  const Trace reference = Fly(plain, plain_actions, 100);
  const int expected_group[] = {3, 3, 1};
  const int threads_of[] = {1, 2, 4};
  for (int k = 0; k < 3; ++k) {
    VecEnv<GroupWalkEnv> vec(VecEnvOptions{7, threads_of[k], 42}, 20);
    EXPECT_EQ(vec.group_size(), expected_group[k]) << threads_of[k] << " threads";
    vec.Reset();
    Rng actions_rng(3);
    const Trace t = Fly(vec, actions_rng, 100);
    EXPECT_EQ(t.obs, reference.obs) << threads_of[k] << " threads";
    EXPECT_EQ(t.final_obs, reference.final_obs);
    EXPECT_EQ(t.rewards, reference.rewards);
    EXPECT_EQ(t.flags, reference.flags);
    EXPECT_EQ(vec.env(6).last_group(), 1);  // the 7th: a group of its own either way
    for (int i = 0; i < 6; ++i) EXPECT_EQ(vec.env(i).last_group(), expected_group[k]) << i;
  }
}

TEST(VecEnvTest, SaveRestoreReplaysExactly) {
  WalkVec a(VecEnvOptions{3, 2, 5}, 15);
  a.Reset();
  Rng actions_a(11);
  Fly(a, actions_a, 23);  // mid-episode, after some resets
  std::stringstream state;
  const VectorEnv& written = a;  // through the interface, as a training checkpoints any env
  written.WriteState(state);
  Rng actions_b = actions_a;

  WalkVec b(VecEnvOptions{3, 1, 999}, 15);  // another seed: everything comes from the stream
  VectorEnv& read = b;
  read.ReadState(state);
  EXPECT_EQ(b.observations(), a.observations());
  // Infos are the envs' own after a read (the batch's are read right after each Step only).
  for (int i = 0; i < 3; ++i) EXPECT_EQ(b.infos()[i].steps, a.env(i).info().steps);
  const Trace ta = Fly(a, actions_a, 60);
  const Trace tb = Fly(b, actions_b, 60);
  EXPECT_EQ(ta.obs, tb.obs);
  EXPECT_EQ(ta.final_obs, tb.final_obs);
  EXPECT_EQ(ta.rewards, tb.rewards);
  EXPECT_EQ(ta.flags, tb.flags);
}

TEST(VecEnvTest, ReadStateRefusesAnotherShapeOrATruncatedStream) {
  WalkVec a(VecEnvOptions{2, 1, 0}, 10);
  a.Reset();
  std::ostringstream out;
  a.WriteState(out);
  const std::string bytes = out.str();
  WalkVec other(VecEnvOptions{3, 1, 0}, 10);
  std::istringstream in(bytes);
  EXPECT_THROW(other.ReadState(in), std::runtime_error);
  WalkVec same(VecEnvOptions{2, 1, 0}, 10);
  std::istringstream cut(bytes.substr(0, bytes.size() - 1));
  EXPECT_THROW(same.ReadState(cut), std::runtime_error);
}

TEST(VecEnvTest, RejectsBadActionShapes) {
  WalkVec vec(VecEnvOptions{2, 1, 0}, 10);
  vec.Reset();
  EXPECT_THROW(vec.Step(BatchMatrix::Zero(3, 1)), std::logic_error);
  EXPECT_THROW(vec.Step(BatchMatrix::Zero(2, 2)), std::logic_error);
}

// A VecEnv of no envs is the caller's bug (the config refuses vec_env.num_envs = 0 as bad input
// before one is built): std::logic_error, the command's "internal error" (exit 1), never the
// BadInputError that means "fix your input" (exit 2).
TEST(VecEnvTest, NoEnvsIsABrokenContractNotBadInput) {
  try {
    WalkVec vec(VecEnvOptions{0, 1, 0}, 10);
    FAIL() << "built a VecEnv of 0 envs";
  } catch (const BadInputError& e) {
    FAIL() << "bad input: " << e.what();
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "VecEnv: num_envs must be at least 1");
  }
}

class CountingObserver : public VecEnvObserver {
 public:
  void OnReset() override { ++resets; }
  void OnStep() override { ++steps; }
  int resets = 0, steps = 0;
};

TEST(VecEnvTest, TellsItsObserverAfterEveryResetAndStep) {
  WalkVec vec(VecEnvOptions{2, 1, 0}, 10);
  CountingObserver observer;
  vec.set_observer(&observer);
  vec.Reset();
  BatchMatrix actions = BatchMatrix::Zero(2, 1);
  for (int k = 0; k < 4; ++k) vec.Step(actions);
  EXPECT_EQ(observer.resets, 1);
  EXPECT_EQ(observer.steps, 4);
}

TEST(VecEnvTest, SteppingAllocatesNothing) {
  WalkVec vec(VecEnvOptions{4, 2, 0}, 3);
  vec.Reset();
  BatchMatrix actions = BatchMatrix::Zero(4, 1);
  vec.Step(actions);
  testing::AllocationCounter allocations;
  for (int k = 0; k < 50; ++k) vec.Step(actions);  // resets included
  EXPECT_EQ(allocations.count(), 0);
}

TEST(EnvSpecTest, ClipsOnlyToFiniteBounds) {
  EnvSpec unbounded = EnvSpec::Unbounded(1, 2, 0);
  EXPECT_FALSE(unbounded.HasActionBounds());
  BatchMatrix a(1, 2);
  a << 5.0f, -5.0f;
  ClipToActionBounds(unbounded, a);
  EXPECT_EQ(a(0, 0), 5.0f);
  EnvSpec bounded = unbounded;
  bounded.action_low = {-1.0f, -2.0f};
  bounded.action_high = {1.0f, 2.0f};
  EXPECT_TRUE(bounded.HasActionBounds());
  ClipToActionBounds(bounded, a);
  EXPECT_EQ(a(0, 0), 1.0f);
  EXPECT_EQ(a(0, 1), -2.0f);
  // NaN stays NaN (as np.clip keeps it), so the env still sees, and flags, an invalid action.
  a << std::numeric_limits<float>::quiet_NaN(), 0.5f;
  ClipToActionBounds(bounded, a);
  EXPECT_TRUE(std::isnan(a(0, 0)));
  EXPECT_EQ(a(0, 1), 0.5f);
}

}  // namespace
}  // namespace airpilot::core
