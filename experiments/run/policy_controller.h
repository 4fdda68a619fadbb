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
// `rows` observations (row-major, rows x the task's size) -> `rows` actions (rows x 3),
// deterministic, row i's action from row i alone: one call for episodes flown together.
using BatchPolicyFunction =
    std::function<void(const float* observations, int rows, float* actions)>;

// A one-row policy called row by row: each episode gets exactly the numbers it gets flown alone
// (a batched forward may round differently).
inline BatchPolicyFunction RowByRow(PolicyFunction policy, int observation_size, int action_size) {
  return [policy = std::move(policy), observation_size, action_size](const float* observations,
                                                                     int rows, float* actions) {
    for (int i = 0; i < rows; ++i) {
      policy(observations + static_cast<size_t>(i) * observation_size,
             actions + static_cast<size_t>(i) * action_size);
    }
  };
}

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
