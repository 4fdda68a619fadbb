// PolicyController: observation -> a trained PPO policy's deterministic action. "airpilot" when
// the policy outputs gains, "pure-drl" when it outputs velocity setpoints.
#pragma once

#include <memory>
#include <string>

#include "agents/baselines/controller.h"
#include "agents/ppo/ppo_trainer.h"

namespace airpilot {

class PolicyController : public agents::Controller {
 public:
  PolicyController(std::shared_ptr<agents::PpoTrainer> policy, std::string name,
                   std::string action_mode)
      : policy_(std::move(policy)), name_(std::move(name)), action_mode_(std::move(action_mode)) {}
  std::string name() const override { return name_; }
  std::string action_mode() const override { return action_mode_; }
  void Act(const agents::ControllerInput& input, float* action) override {
    if (obs_.cols() != input.observation_size) obs_.resize(1, input.observation_size);
    for (int i = 0; i < input.observation_size; ++i) obs_(0, i) = input.observation[i];
    policy_->Act(obs_, /*deterministic=*/true, actions_);
    for (int i = 0; i < actions_.cols(); ++i) action[i] = actions_(0, i);
  }

 private:
  std::shared_ptr<agents::PpoTrainer> policy_;
  std::string name_, action_mode_;
  agents::BatchMatrix obs_, actions_;
};

}  // namespace airpilot
