// Controller: what the env lets a controller see (observation, target, measured state) -> one
// action row in the env's action mode. Every controller the gym compares implements it.
#pragma once

#include <Eigen/Core>
#include <string>

namespace airpilot::agents {

struct ControllerInput {
  const float* observation = nullptr;
  int observation_size = 0;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();    // m, ENU, the current leg's target
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, ENU, measured
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // m/s, ENU, measured
  double dt = 0.04;                                    // s, one agent step
  // The target moves every step (the track task's reference; velocity is then relative to the
  // reference's, so that -velocity is de/dt): a changed target is no new leg.
  bool moving_target = false;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  // The env action mode it needs: "gains", "velocity" or "position".
  virtual std::string action_mode() const = 0;
  virtual void Act(const ControllerInput& input, float* action) = 0;
};

}  // namespace airpilot::agents
