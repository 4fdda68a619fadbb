// QuadrotorModel: MJCF file -> compiled mjModel + the ids of every named element the env needs +
// the rotor constants read from the model's <custom> numerics. Read-only after loading.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/errors.h"
#include "envs/control/cascade.h"
#include "envs/control/motor_model.h"

namespace airpilot {

// A model file that cannot be used: the message names the file and the missing element.
class ModelError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

struct QuadrotorIds {
  int body = -1;                     // the drone's body
  int qpos_adr = -1, qvel_adr = -1;  // of its free joint
  int imu_site = -1;
  std::array<int, 4> rotor_site{};
  std::array<int, 4> actuator{};  // rotor1..rotor4, PX4 motor order
  int sensor_position = -1, sensor_attitude = -1, sensor_linear_velocity = -1,
      sensor_body_rates = -1;  // sensordata addresses
  int hover_key = -1;
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

class QuadrotorModel {
 public:
  // Loads and checks the model; throws ModelError naming `path` and what is wrong.
  explicit QuadrotorModel(const std::string& path);

  const mjModel* model() const { return model_.get(); }
  const std::string& path() const { return path_; }
  const QuadrotorIds& ids() const { return ids_; }
  const control::RotorParams& rotor() const { return rotor_; }
  // Rotor positions relative to the centre of mass (body FRD) and spins, for the allocator.
  const control::QuadGeometry& geometry() const { return geometry_; }
  double rotor_drag_coefficient() const { return rotor_drag_coefficient_; }
  const Eigen::Vector3d& body_drag() const { return body_drag_; }  // N/(m/s)^2, body FLU
  double mass() const { return model_->body_subtreemass[ids_.body]; }
  double physics_rate_hz() const { return 1.0 / model_->opt.timestep; }

 private:
  std::string path_;
  ModelPtr model_;
  QuadrotorIds ids_;
  control::RotorParams rotor_;
  control::QuadGeometry geometry_;
  double rotor_drag_coefficient_ = 0.0;
  Eigen::Vector3d body_drag_ = Eigen::Vector3d::Zero();
};

}  // namespace airpilot
