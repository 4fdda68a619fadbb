// Training through the env registry: a task registered inside the test (a 1-D reach on the
// drone: its own files would be the Reach1DTask below and one registry line) is trained by PPO
// with RunTraining and evaluated by the registry's evaluation, exactly as `airpilot train` runs
// the built-in ones.
#include "experiments/run/training.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "common/binary_io.h"
#include "common/rng.h"
#include "envs/core/task.h"
#include "envs/core/vec_env.h"
#include "envs/drone_env.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/env_registry.h"
#include "experiments/config/env_setup.h"
#include "experiments/config/toml_writer.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

// Reach1D: one action in [-1, 1] -> the drone's velocity setpoint along x (m/s, ENU) at its
// start height -> reward -|x - target_x| per agent step -> observation [x - target_x, vx];
// truncated after episode_steps (never terminated).
struct Reach1DParams {
  double target_x = 1.0;  // m, ENU
  int episode_steps = 40;

  void Describe(ParamList& p) {
    p.Add("target_x", target_x, "m", -3, 3, "the target's x (ENU)");
    p.Add("episode_steps", episode_steps, "steps", 1, 10000, "agent steps per episode");
  }
};

struct Reach1DState {
  Rng rng;  // the drone's per-episode randomisation
  int steps = 0;
  double episode_return = 0.0;

  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.rng, s.steps, s.episode_return);
  }
};

struct Reach1DInfo {
  uint32_t flags = 0;
  double final_error_m = 0.0;  // |x - target_x| after the step

  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.flags, s.final_error_m);
  }
};

class Reach1DTask {
 public:
  using Params = Reach1DParams;
  using State = Reach1DState;
  using Info = Reach1DInfo;
  using Metrics = Reach1DInfo;
  using Before = int;  // nothing from before the physics

  explicit Reach1DTask(const Params& params) : params_(params) {}

  int observation_size() const { return 2; }
  static constexpr int action_size() { return 1; }
  void SetActionBounds(core::EnvSpec& spec) const {
    spec.action_low[0] = -1.0f;
    spec.action_high[0] = 1.0f;
  }
  int episode_steps() const { return params_.episode_steps; }
  void Seed(uint64_t seed) { state_.rng.Seed(seed, 0); }
  void Reset(Drone& drone, float* observation) {
    drone.Reset(Eigen::Vector3d(0.0, 0.0, 1.5), state_.rng);
    state_.steps = 0;
    state_.episode_return = 0.0;
    WriteObservation(drone, observation);
  }
  void ApplyAction(const float* action, Drone& drone, Info& info) {
    info.flags = 0;
    const double a = std::isfinite(action[0]) ? std::clamp<double>(action[0], -1.0, 1.0) : 0.0;
    drone.SetVelocitySetpoint(Eigen::Vector3d(a, 0.0, 0.0), 0.0);
  }
  Before BeforeStep(const Drone&) const { return 0; }
  core::StepResult Evaluate(const Drone& drone, const DroneStepResult& physics, Before,
                            Info& info) {
    ++state_.steps;
    core::StepResult r;
    info.final_error_m = std::abs(drone.position().x() - params_.target_x);
    r.reward = physics.diverged ? -10.0 : -info.final_error_m;
    r.truncated = physics.diverged || state_.steps >= params_.episode_steps;
    state_.episode_return += r.reward;
    return r;
  }
  void WriteObservation(const Drone& drone, float* observation) const {
    observation[0] = static_cast<float>(drone.position().x() - params_.target_x);
    observation[1] = static_cast<float>(drone.velocity().x());
  }
  const State& state() const { return state_; }
  void set_state(const State& s) { state_ = s; }
  void WriteState(BinaryWriter& out) const { out.Field(state_); }
  void ReadState(BinaryReader& in) { in.Field(state_, "reach1d state"); }

 private:
  Params params_;
  State state_;
};

static_assert(core::Task<Reach1DTask, Drone, DroneStepResult>);
using Reach1DEnv = DroneTaskEnv<Reach1DTask>;

// The registry line of the task, with its own [reach1d] section.
EnvEntry Reach1DEntry(std::shared_ptr<Reach1DParams> params) {
  EnvEntry e;
  e.name = "reach1d";
  e.doc = "a 1-D reach on the drone (a test's task)";
  e.drone = true;
  e.sections = [params](RunConfig&) {
    config::Section s;
    s.name = "reach1d";
    params->Describe(s.params);
    return std::vector<config::Section>{std::move(s)};
  };
  e.vec_env_options = [](const RunConfig& c) {
    return core::VecEnvOptions{c.env.vec_env.num_envs, 1,
                               static_cast<uint64_t>(c.env.vec_env.seed)};
  };
  e.vec_env_keys = {"vec_env.num_envs", "", "vec_env.seed"};
  e.spec = [params](const RunConfig&) {
    core::EnvSpec spec = core::EnvSpec::Unbounded(2, 1, params->episode_steps);
    Reach1DTask(*params).SetActionBounds(spec);
    return spec;
  };
  e.make_vec_env = [params](const RunConfig& c, std::shared_ptr<const QuadrotorModel> model,
                            const core::VecEnvOptions& o) -> std::unique_ptr<core::VectorEnv> {
    return std::make_unique<core::VecEnv<Reach1DEnv>>(o, model, c.env, *params);
  };
  e.metrics = {"mean_return"};
  return e;
}

// The built-in envs plus the test's one.
EnvRegistry RegistryWithReach(std::shared_ptr<Reach1DParams> params) {
  EnvRegistry r = BuiltinEnvs();
  r.Add(Reach1DEntry(std::move(params)));
  return r;
}

// The mean return of `policy` over `episodes` episodes of one Reach1DEnv seeded `seed`, flown
// here by hand: what the registry's evaluation must give.
double FlownByHand(const PolicyFunction& policy, const RunConfig& c, const Reach1DParams& params,
                   int episodes, uint64_t seed) {
  Reach1DEnv env(LoadModel(c.env), c.env, params, seed);
  float obs[2], action[1];
  double total = 0.0;
  for (int k = 0; k < episodes; ++k) {
    env.Reset(obs);
    core::StepResult r;
    do {
      policy(obs, action);
      action[0] = std::clamp(action[0], -1.0f, 1.0f);
      r = env.Step(action, obs);
      total += static_cast<float>(r.reward);  // the VecEnv keeps float rewards
    } while (!r.terminated && !r.truncated);
  }
  return total / episodes;
}

TEST(TrainingTest, TrainsAndEvaluatesATaskRegisteredInTheTest) {
  auto params = std::make_shared<Reach1DParams>();
  const EnvRegistry registry = RegistryWithReach(params);
  RunConfig config;
  config.registry = &registry;
  std::vector<config::Section> sections = RunSections(config);
  config::LoadConfig(
      "",
      {"train.task=reach1d", "reach1d.target_x=1.5", "reach1d.episode_steps=100",
       "train.timesteps=16384", "train.eval_interval=0", "train.checkpoint_interval=0",
       "train.eval_episodes=2", "vec_env.num_envs=2", "ppo.n_steps=512", "ppo.batch_size=128",
       "ppo.n_epochs=10", "ppo.learning_rate=0.001"},
      sections);
  ASSERT_EQ(&config.env_entry(), registry.Find("reach1d"));
  EXPECT_EQ(params->target_x, 1.5);  // its own section was read
  const std::string toml = config::ToToml(sections);
  EXPECT_NE(toml.find("task = \"reach1d\""), std::string::npos);
  EXPECT_NE(toml.find("[reach1d]"), std::string::npos);

  const testing::TempDir dir("training_test");
  TrainOptions options;
  options.out_dir = (dir.path() / "train").string();
  const TrainResult r = RunTraining(config, toml, options);
  EXPECT_EQ(r.timesteps, 16384);
  ASSERT_FALSE(r.curves.updates.empty());

  // The registry's evaluation flies the task's env: the same mean return as by hand.
  const PolicyFunction trained = PolicyOf(r.policy);
  const double by_hand = FlownByHand(trained, config, *params, 2, 1000);
  EXPECT_DOUBLE_EQ(r.final_evaluation.mean_return, by_hand);
  EXPECT_DOUBLE_EQ(EvaluatePolicy(trained, config, LoadModel(config.env)).summary.mean_return,
                   by_hand);
  // It learned: hovering where it starts (action 0) scores -1.5 per step.
  const double hover =
      FlownByHand([](const float*, float* a) { a[0] = 0.0f; }, config, *params, 2, 1000);
  EXPECT_GT(r.final_evaluation.mean_return, 0.6 * hover)
      << "trained " << r.final_evaluation.mean_return << ", hovering " << hover;

  // The task's own state goes through the checkpoint: a resumed run continues.
  options.resume = true;
  config.train.timesteps = 17408;
  EXPECT_EQ(RunTraining(config, toml, options).timesteps, 17408);
}

TEST(TrainingTest, AnUnknownTaskListsTheKnownOnes) {
  auto params = std::make_shared<Reach1DParams>();
  const EnvRegistry registry = RegistryWithReach(params);
  RunConfig config;
  config.registry = &registry;
  std::vector<config::Section> sections = RunSections(config);
  try {
    config::LoadConfig("", {"train.task=reach2d"}, sections);
    FAIL() << "an unknown task was accepted";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("train.task"), std::string::npos) << what;
    EXPECT_NE(what.find("known: goto, pendulum, track, reach1d"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace airpilot
