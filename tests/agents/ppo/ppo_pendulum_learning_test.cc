// End-to-end: PPO with RL Baselines3 Zoo's Pendulum-v1 config (no gSDE) learns the swing-up.
// Seeded, so the result is the same on every run and machine family; the threshold leaves a wide
// margin (the seeds tried reach about -190 in 100k steps; a random policy gets about -1200).
#include <gtest/gtest.h>

#include "agents/ppo/ppo_trainer.h"
#include "envs/pendulum/pendulum_env.h"

namespace airpilot::agents {
namespace {

using pendulum::PendulumVecEnv;

PpoParams ZooParams(int seed) {
  PpoParams p;
  p.n_steps = 1024;
  p.gamma = 0.9;
  p.gae_lambda = 0.95;
  p.n_epochs = 10;
  p.learning_rate = 1e-3;
  p.clip_range = 0.2;
  p.batch_size = 64;
  p.ent_coef = 0.0;
  p.shared_trunk = false;  // SB3's default MlpPolicy
  p.seed = seed;
  return p;
}

// Mean return of 10 episodes of 200 steps from fresh starts (seeds 1000..1009).
double EvaluateDeterministic(PpoTrainer& trainer) {
  PendulumVecEnv eval(10, 1000);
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

TEST(PpoPendulumLearningTest, ZooConfigSwingsUpWithin100kSteps) {
  PendulumVecEnv env(4, 0);
  PpoTrainer trainer(3, 1, 4, ZooParams(0));
  const double before = EvaluateDeterministic(trainer);
  trainer.Learn(env, 100000);
  const double after = EvaluateDeterministic(trainer);
  RecordProperty("return_before", std::to_string(before));
  RecordProperty("return_after", std::to_string(after));
  EXPECT_LT(before, -900.0);
  EXPECT_GT(after, -400.0);
  EXPECT_GT(trainer.mean_episode_return(), -500.0);
}

}  // namespace
}  // namespace airpilot::agents
