// QuadrotorModel: a scene MJCF + an airframe (envs/airframe.h) -> the scene compiled with the
// airframe's MJCF as its "airframe.xml" (MuJoCo 2.2's VFS) -> mjModel + the ids of every element
// the airframe names + its rotor constants, checked against the MJCF. Read-only after loading.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/errors.h"
#include "envs/airframe.h"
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

// The airframe's MJCF (its folder's `mjcf` file) as bytes; ModelError naming its airframe.toml.
std::string ReadMjcf(const Airframe& airframe);

// The files of the airframe's folder that a scene at main_path sees in MuJoCo's VFS under their
// own names (meshes, textures, its MJCF's includes), besides its MJCF as "airframe.xml": MuJoCo 2.2
// looks every file up in the VFS by its name without folders before the disk. Left out: its
// airframe.toml, README.md, own scene and MJCF (a scene that includes the MJCF by its own name
// gets the file beside it: a user's edited copy stays theirs), and a file named as the main file
// (MuJoCo would read it instead of the main file). Sorted.
std::vector<std::string> AirframeVfsFiles(const Airframe& airframe, const std::string& main_path);

class QuadrotorModel {
 public:
  // Loads `path` (a scene) with the airframe's files in a VFS (models/airframes/README.md) and
  // checks it against the airframe; throws ModelError naming the file, the element and the key.
  QuadrotorModel(const std::string& path, const Airframe& airframe);

  const mjModel* model() const { return model_.get(); }
  const std::string& path() const { return path_; }
  const QuadrotorIds& ids() const { return ids_; }
  const Airframe& airframe() const { return airframe_; }
  const control::RotorParams& rotor() const { return airframe_.rotor; }
  // Rotor positions relative to the centre of mass (body FRD) and spins, for the allocator.
  const control::QuadGeometry& geometry() const { return geometry_; }
  double rotor_drag_coefficient() const { return airframe_.rotor_drag_coefficient; }
  const Eigen::Vector3d& body_drag() const { return airframe_.body_drag; }  // N/(m/s)^2, FLU
  double mass() const { return model_->body_subtreemass[ids_.body]; }
  double physics_rate_hz() const { return 1.0 / model_->opt.timestep; }

 private:
  std::string path_;
  Airframe airframe_;
  ModelPtr model_;
  QuadrotorIds ids_;
  control::QuadGeometry geometry_;
};

}  // namespace airpilot
