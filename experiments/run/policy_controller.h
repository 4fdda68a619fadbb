// PolicyController: observation -> a deterministic policy's action (a trained PPO's, or a Python
// callable's through the bindings). "airpilot" when the policy outputs gains, "pure-drl" when it
// outputs velocity setpoints.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "agents/baselines/controller.h"
#include "agents/ppo/ppo_trainer.h"

namespace airpilot {

// One observation (the task's size) -> one action (3 values), deterministic.
using PolicyFunction = std::function<void(const float* observation, float* action)>;

// A trained PPO's deterministic action. Each copy has its own buffers: one per controller.
PolicyFunction PolicyOf(std::shared_ptr<agents::PpoTrainer> policy);

class PolicyController : public agents::Controller {
 public:
  PolicyController(PolicyFunction policy, std::string name, std::string action_mode)
      : policy_(std::move(policy)), name_(std::move(name)), action_mode_(std::move(action_mode)) {}
  std::string name() const override { return name_; }
  std::string action_mode() const override { return action_mode_; }
  void Act(const agents::ControllerInput& input, float* action) override {
    policy_(input.observation, action);
  }

 private:
  PolicyFunction policy_;
  std::string name_, action_mode_;
};

}  // namespace airpilot
