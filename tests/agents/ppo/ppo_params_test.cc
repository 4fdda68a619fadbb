#include "agents/ppo/ppo_params.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace airpilot::agents {
namespace {

bool HasError(const std::vector<ParamError>& errors, const std::string& key) {
  return std::any_of(errors.begin(), errors.end(),
                     [&](const ParamError& e) { return e.key == key; });
}

TEST(PpoParamsTest, DefaultsAreSb3sAndValid) {
  const PpoParams p;
  EXPECT_DOUBLE_EQ(p.learning_rate, 3e-4);
  EXPECT_EQ(p.n_steps, 2048);
  EXPECT_EQ(p.batch_size, 64);
  EXPECT_EQ(p.n_epochs, 10);
  EXPECT_DOUBLE_EQ(p.gamma, 0.99);
  EXPECT_DOUBLE_EQ(p.gae_lambda, 0.95);
  EXPECT_DOUBLE_EQ(p.clip_range, 0.2);
  EXPECT_DOUBLE_EQ(p.ent_coef, 0.0);
  EXPECT_DOUBLE_EQ(p.vf_coef, 0.5);
  EXPECT_DOUBLE_EQ(p.max_grad_norm, 0.5);
  EXPECT_TRUE(p.normalize_advantage);
  EXPECT_EQ(p.hidden_size, 64);
  EXPECT_EQ(p.hidden_layers, 2);
  EXPECT_TRUE(p.shared_trunk);
  EXPECT_DOUBLE_EQ(p.log_std_init, 0.0);
  EXPECT_FALSE(p.normalize_observations);
  EXPECT_DOUBLE_EQ(p.adam_eps, 1e-5);
  EXPECT_EQ(p.seed, 0);
  EXPECT_TRUE(p.Validate().empty());
  EXPECT_TRUE(p.Validate(8).empty());
}

TEST(PpoParamsTest, DescribeListsEveryFieldWithADoc) {
  PpoParams p;
  ParamList list;
  p.Describe(list);
  EXPECT_EQ(list.params().size(), 19u);
  for (const Param& param : list.params()) EXPECT_FALSE(param.doc.empty()) << param.name;
}

TEST(PpoParamsTest, RangeErrorsNameTheirKey) {
  PpoParams p;
  p.learning_rate = -1e-3;
  p.gamma = 1.5;
  p.n_epochs = 0;
  p.hidden_size = 0;
  p.clip_range = std::nan("");
  const auto errors = p.Validate();
  EXPECT_TRUE(HasError(errors, "learning_rate"));
  EXPECT_TRUE(HasError(errors, "gamma"));
  EXPECT_TRUE(HasError(errors, "n_epochs"));
  EXPECT_TRUE(HasError(errors, "hidden_size"));
  EXPECT_TRUE(HasError(errors, "clip_range"));
  EXPECT_FALSE(HasError(errors, "batch_size"));
}

TEST(PpoParamsTest, ZeroLearningRateAndClipAreErrors) {
  PpoParams p;
  p.learning_rate = 0.0;
  p.clip_range = 0.0;
  p.max_grad_norm = 0.0;
  const auto errors = p.Validate();
  EXPECT_TRUE(HasError(errors, "learning_rate"));
  EXPECT_TRUE(HasError(errors, "clip_range"));
  EXPECT_TRUE(HasError(errors, "max_grad_norm"));
}

TEST(PpoParamsTest, BatchLargerThanTheRolloutIsAnError) {
  PpoParams p;
  p.n_steps = 16;
  p.batch_size = 64;
  EXPECT_TRUE(HasError(p.Validate(2), "batch_size"));
  EXPECT_FALSE(HasError(p.Validate(4), "batch_size"));  // 16 x 4 = 64
}

TEST(PpoParamsTest, NeedsAtLeastOneEnv) {
  EXPECT_TRUE(HasError(PpoParams().Validate(0), "n_envs"));
}

TEST(PpoParamsTest, SingleSampleMinibatchCannotNormaliseAdvantages) {
  PpoParams p;
  p.batch_size = 1;
  EXPECT_TRUE(HasError(p.Validate(), "batch_size"));
  p.normalize_advantage = false;
  EXPECT_TRUE(p.Validate().empty());
}

}  // namespace
}  // namespace airpilot::agents
