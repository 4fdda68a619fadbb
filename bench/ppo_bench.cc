// PPO benchmarks: one minibatch of 64 (forward + backward + gradient clip + Adam) on the paper's
// actor-critic (obs 3, 64-64 tanh, act 3; shared trunk, and separate nets as SB3's default), a
// full update of 2048 samples x 10 epochs, pendulum stepping, and whole training runs on the
// pendulum (RL Zoo config, 100k steps, 3 seeds; the paper's config, 20,480 steps) whose wall
// time and reached return are reported as counters (Iterations(1): these are measurements, not
// microbenchmarks; filter them out with --benchmark_filter=-Run for quick runs).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>

#include "agents/nn/adam.h"
#include "agents/nn/gradient_clipping.h"
#include "agents/ppo/actor_critic.h"
#include "agents/ppo/ppo_loss.h"
#include "agents/ppo/ppo_params.h"
#include "agents/ppo/ppo_trainer.h"
#include "common/rng.h"
#include "envs/pendulum/pendulum_env.h"

namespace airpilot::agents {
namespace {

constexpr int kMinibatch = 64;

void BM_PpoMinibatch(benchmark::State& state) {
  ActorCriticShape shape;
  shape.observation_size = 3;
  shape.action_size = 3;
  shape.hidden_size = 64;
  shape.hidden_layers = 2;
  shape.shared_trunk = state.range(0) != 0;
  const ActorCriticLayout layout = MakeActorCriticLayout(shape);
  Rng rng(1);
  Eigen::VectorXf params(layout.parameter_count);
  InitActorCritic(layout, 0.0, {0.0, 0.0, 0.0}, rng, params.data());
  BatchMatrix obs(kMinibatch, 3), actions(kMinibatch, 3);
  Eigen::VectorXf old_log_probs(kMinibatch), advantages(kMinibatch), returns(kMinibatch);
  for (int i = 0; i < kMinibatch; ++i) {
    for (int j = 0; j < 3; ++j) {
      obs(i, j) = static_cast<float>(rng.Normal());
      actions(i, j) = static_cast<float>(rng.Normal());
    }
    old_log_probs(i) = static_cast<float>(-2.8 + 0.1 * rng.Normal());
    advantages(i) = static_cast<float>(rng.Normal());
    returns(i) = static_cast<float>(rng.Normal());
  }
  PpoLossWorkspace<float> ws = MakePpoLossWorkspace<float>(layout, kMinibatch);
  Eigen::VectorXf gradient(layout.parameter_count);
  nn::AdamState adam = nn::MakeAdamState(layout.parameter_count);
  nn::AdamParams adam_params;
  adam_params.learning_rate = 3e-4;
  adam_params.eps = 1e-5;
  const PpoLossCoefficients coefficients;
  for (auto _ : state) {
    const PpoLossStats s =
        PpoLossAndGradient<float>(layout, params.data(), obs, actions, old_log_probs, advantages,
                                  returns, coefficients, ws, gradient.data());
    nn::ClipGradientNorm(gradient, 0.5);
    nn::AdamStep(adam_params, gradient, adam, params);
    benchmark::DoNotOptimize(s.loss);
    benchmark::ClobberMemory();
  }
  state.counters["params"] = layout.parameter_count;
}
BENCHMARK(BM_PpoMinibatch)->ArgName("shared")->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

PpoParams PaperParams() {
  PpoParams p;  // the defaults are the paper's: lr 3e-4, n_steps 2048, batch 64, 10 epochs
  p.shared_trunk = true;
  return p;
}

// One update (2048 samples x 10 epochs = 320 minibatches) on a rollout collected once.
void BM_PpoUpdate(benchmark::State& state) {
  pendulum::PendulumVecEnv env(1, 0);
  PpoTrainer trainer(3, 1, 1, PaperParams());
  trainer.CollectRollout(env);
  for (auto _ : state) {
    const PpoStats s = trainer.Update();
    benchmark::DoNotOptimize(s.loss);
  }
}
BENCHMARK(BM_PpoUpdate)->Unit(benchmark::kMillisecond);

// 2048 steps of one pendulum with the policy's forward passes, GAE included.
void BM_PpoCollectRollout(benchmark::State& state) {
  pendulum::PendulumVecEnv env(1, 0);
  PpoTrainer trainer(3, 1, 1, PaperParams());
  for (auto _ : state) trainer.CollectRollout(env);
}
BENCHMARK(BM_PpoCollectRollout)->Unit(benchmark::kMillisecond);

void BM_PendulumStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  pendulum::PendulumVecEnv env(n, 0);
  env.Reset();
  BatchMatrix actions = BatchMatrix::Constant(n, 1, 0.5f);
  for (auto _ : state) {
    env.Step(actions);
    benchmark::DoNotOptimize(env.rewards().data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_PendulumStep)->Arg(1)->Arg(4);

// Mean deterministic return of 10 fresh episodes (seeds 1000..1009).
double EvaluateReturn(PpoTrainer& trainer) {
  pendulum::PendulumVecEnv eval(10, 1000);
  eval.Reset();
  Eigen::VectorXd returns = Eigen::VectorXd::Zero(10);
  BatchMatrix actions;
  for (int t = 0; t < 200; ++t) {
    trainer.Act(eval.observations(), true, actions);
    ClipToActionBounds(eval.spec(), actions);
    eval.Step(actions);
    returns += eval.rewards().cast<double>();
  }
  return returns.mean();
}

// RL Baselines3 Zoo's Pendulum-v1 PPO config without gSDE, separate networks, 100k steps.
void BM_PpoRunPendulumZoo100k(benchmark::State& state) {
  PpoParams p;
  p.n_steps = 1024;
  p.gamma = 0.9;
  p.gae_lambda = 0.95;
  p.n_epochs = 10;
  p.learning_rate = 1e-3;
  p.clip_range = 0.2;
  p.batch_size = 64;
  p.ent_coef = 0.0;
  p.shared_trunk = false;
  p.seed = static_cast<int>(state.range(0));
  double train_return = 0.0, eval_return = 0.0;
  for (auto _ : state) {
    pendulum::PendulumVecEnv env(4, p.seed);
    PpoTrainer trainer(3, 1, 4, p);
    trainer.Learn(env, 100000);
    state.PauseTiming();
    train_return = trainer.mean_episode_return();
    eval_return = EvaluateReturn(trainer);
    state.ResumeTiming();
  }
  state.counters["train_return"] = train_return;
  state.counters["eval_return"] = eval_return;
}
BENCHMARK(BM_PpoRunPendulumZoo100k)
    ->ArgName("seed")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

// The paper's config (shared trunk, lr 3e-4, n_steps 2048, batch 64, 10 epochs), one env,
// 20,480 steps = 10 updates, as the SB3 reference run.
void BM_PpoRunPendulumPaper20k(benchmark::State& state) {
  for (auto _ : state) {
    pendulum::PendulumVecEnv env(1, 0);
    PpoTrainer trainer(3, 1, 1, PaperParams());
    trainer.Learn(env, 20480);
    benchmark::DoNotOptimize(trainer.parameters().data());
  }
}
BENCHMARK(BM_PpoRunPendulumPaper20k)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace airpilot::agents
