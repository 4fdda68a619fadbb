#include "agents/ppo/ppo_checkpoint.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "agents/ppo/ppo_trainer.h"

namespace airpilot::agents::ppo_checkpoint {
namespace {

// Every hyperparameter away from its default, so that one the header dropped would read back
// as the default and show.
PpoParams UnusualParams() {
  PpoParams p;
  p.learning_rate = 1.25e-3;
  p.n_steps = 96;
  p.batch_size = 40;
  p.n_epochs = 3;
  p.gamma = 0.9;
  p.gae_lambda = 0.8;
  p.clip_range = 0.1;
  p.ent_coef = 0.01;
  p.vf_coef = 0.25;
  p.max_grad_norm = 2.0;
  p.normalize_advantage = false;
  p.hidden_size = 16;
  p.hidden_layers = 1;
  p.shared_trunk = false;
  p.log_std_init = -0.5;
  p.initial_action = {-1.0, 0.5, 1.0};
  p.normalize_observations = true;
  p.adam_eps = 1e-7;
  p.seed = 42;
  return p;
}

// A field's value as text, to compare two Describe lists by name.
std::string ValueOf(const Param& p) {
  std::ostringstream s;
  s.precision(17);
  switch (p.kind) {
    case ParamKind::kDouble:
      s << *static_cast<const double*>(p.ptr);
      break;
    case ParamKind::kInt:
      s << *static_cast<const int*>(p.ptr);
      break;
    case ParamKind::kBool:
      s << *static_cast<const bool*>(p.ptr);
      break;
    case ParamKind::kVec3:
      for (double v : *static_cast<const Vec3Param*>(p.ptr)) s << v << ' ';
      break;
    default:
      ADD_FAILURE() << p.name << " has a kind the checkpoint cannot store";
  }
  return s.str();
}

std::string HeaderBytes(const Architecture& a, const PpoParams& params) {
  std::ostringstream out;
  BinaryWriter w(out);
  WriteHeader(w, a, params);
  return out.str();
}

Header ReadHeaderOf(const std::string& bytes) {
  std::istringstream in(bytes);
  BinaryReader r(in);
  return ReadHeader(r);
}

Architecture SomeArchitecture() {
  Architecture a;
  a.observation_size = 13;
  a.action_size = 3;
  a.num_envs = 5;
  a.hidden_size = 16;
  a.hidden_layers = 1;
  a.shared_trunk = 0;
  a.normalize_observations = 1;
  a.parameter_count = 1234567890123;
  return a;
}

TEST(PpoCheckpointFormatTest, TheHeaderRoundTripsTheArchitectureAndEveryHyperparameter) {
  PpoParams written = UnusualParams();
  Header h = ReadHeaderOf(HeaderBytes(SomeArchitecture(), written));
  EXPECT_EQ(h.architecture, SomeArchitecture()) << h.architecture.ToString();
  PpoParams defaults;
  ParamList expected, read, plain;
  written.Describe(expected);
  h.params.Describe(read);
  defaults.Describe(plain);
  ASSERT_EQ(read.params().size(), expected.params().size());
  for (size_t k = 0; k < expected.params().size(); ++k) {
    const Param& e = expected.params()[k];
    EXPECT_NE(ValueOf(e), ValueOf(plain.params()[k])) << e.name << ": make UnusualParams change it";
    EXPECT_EQ(ValueOf(read.params()[k]), ValueOf(e)) << e.name;
  }
}

TEST(PpoCheckpointFormatTest, AnUnknownHyperparameterIsRefusedByName) {
  std::string bytes = HeaderBytes(SomeArchitecture(), PpoParams());
  const size_t at = bytes.find("gae_lambda");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 10, "gae_lambdX");
  try {
    ReadHeaderOf(bytes);
    ADD_FAILURE() << "read a header with an unknown hyperparameter";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("\"gae_lambdX\""), std::string::npos) << e.what();
  }
}

TEST(PpoCheckpointFormatTest, TheStateRoundTripsAndANonFinitePartIsRefusedByName) {
  PpoState written = PpoTrainer(3, 1, 2, UnusualParams()).state();
  written.adam.step = 7;
  written.adam.m(1) = 0.25f;
  written.observation_rms.count = 12.5;
  written.rollout_rng.Normal();
  written.timesteps = 192;
  written.iterations = 1;
  written.episodes = 2;
  written.env_started = true;
  written.running_episodes[1] = {-3.5, 17};
  written.recent_returns(0) = -8.0;
  written.recent_lengths(0) = 200.0;
  written.recent_count = 1;
  std::ostringstream out;
  BinaryWriter w(out);
  WriteState(w, written);

  PpoParams other_seed = UnusualParams();
  other_seed.seed = 7;
  PpoState read = PpoTrainer(3, 1, 2, other_seed).state();  // sized as the trainer sizes it
  std::istringstream in(out.str());
  BinaryReader r(in);
  ReadState(r, read);
  EXPECT_EQ(read.parameters, written.parameters);
  EXPECT_EQ(read.adam.step, 7);
  EXPECT_EQ(read.adam.m, written.adam.m);
  EXPECT_EQ(read.adam.v, written.adam.v);
  EXPECT_EQ(read.observation_rms.mean, written.observation_rms.mean);
  EXPECT_EQ(read.observation_rms.count, 12.5);
  EXPECT_EQ(read.rollout_rng, written.rollout_rng);
  EXPECT_EQ(read.shuffle_rng, written.shuffle_rng);
  EXPECT_EQ(read.act_rng, written.act_rng);
  EXPECT_EQ(read.timesteps, 192);
  EXPECT_EQ(read.iterations, 1);
  EXPECT_EQ(read.episodes, 2);
  EXPECT_TRUE(read.env_started);
  EXPECT_EQ(read.running_episodes[1].episode_return, -3.5);
  EXPECT_EQ(read.running_episodes[1].length, 17);
  EXPECT_EQ(read.recent_returns, written.recent_returns);
  EXPECT_EQ(read.recent_lengths, written.recent_lengths);
  EXPECT_EQ(read.recent_count, 1);

  written.adam.v(0) = std::numeric_limits<float>::infinity();
  std::ostringstream bad;
  BinaryWriter wb(bad);
  WriteState(wb, written);
  std::istringstream bad_in(bad.str());
  BinaryReader rb(bad_in);
  try {
    ReadState(rb, read);
    ADD_FAILURE() << "read a state with infinite Adam moments";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Adam moments"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace airpilot::agents::ppo_checkpoint
