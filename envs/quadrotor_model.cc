#include "envs/quadrotor_model.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "envs/frames.h"

namespace airpilot {
namespace {

int Require(const mjModel* m, mjtObj type, const char* name, const char* what,
            const std::string& path) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) {
    throw ModelError(path + ": the model has no " + what + " named '" + name +
                     "' (the Clover env needs it)");
  }
  return id;
}

int RequireSensor(const mjModel* m, const char* name, mjtSensor type, int dim,
                  const std::string& path) {
  const int id = Require(m, mjOBJ_SENSOR, name, "sensor", path);
  if (m->sensor_type[id] != type || m->sensor_dim[id] != dim) {
    throw ModelError(path + ": sensor '" + name + "' has the wrong type or dimension");
  }
  return m->sensor_adr[id];
}

const mjtNum* RequireNumeric(const mjModel* m, const char* name, int size,
                             const std::string& path) {
  const int id = Require(m, mjOBJ_NUMERIC, name, "<custom> numeric", path);
  if (m->numeric_size[id] != size) {
    throw ModelError(path + ": numeric '" + name + "' must have " + std::to_string(size) +
                     " value(s)");
  }
  const mjtNum* data = m->numeric_data + m->numeric_adr[id];
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(data[i])) {
      throw ModelError(path + ": numeric '" + name + "' is not finite");
    }
  }
  return data;
}

}  // namespace

QuadrotorModel::QuadrotorModel(const std::string& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ModelError(path + ": no such model file");
  }
  char error[1024] = "";
  model_.reset(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  if (!model_) {
    throw ModelError(path + ": cannot load MJCF: " + std::string(error));
  }
  const mjModel* m = model_.get();

  ids_.body = Require(m, mjOBJ_BODY, "clover4", "body", path);
  const int joint = Require(m, mjOBJ_JOINT, "root", "free joint", path);
  if (m->jnt_type[joint] != mjJNT_FREE || m->jnt_bodyid[joint] != ids_.body) {
    throw ModelError(path + ": joint 'root' must be the free joint of body 'clover4'");
  }
  ids_.qpos_adr = m->jnt_qposadr[joint];
  ids_.qvel_adr = m->jnt_dofadr[joint];
  ids_.imu_site = Require(m, mjOBJ_SITE, "imu", "site", path);
  for (int i = 0; i < 4; ++i) {
    const std::string name = "rotor" + std::to_string(i + 1);
    ids_.rotor_site[i] = Require(m, mjOBJ_SITE, name.c_str(), "site", path);
    ids_.actuator[i] = Require(m, mjOBJ_ACTUATOR, name.c_str(), "actuator", path);
    const int a = ids_.actuator[i];
    if (m->actuator_trntype[a] != mjTRN_SITE || m->actuator_trnid[2 * a] != ids_.rotor_site[i]) {
      throw ModelError(path + ": actuator '" + name + "' must act on site '" + name + "'");
    }
  }
  ids_.sensor_position = RequireSensor(m, "position", mjSENS_FRAMEPOS, 3, path);
  ids_.sensor_attitude = RequireSensor(m, "attitude", mjSENS_FRAMEQUAT, 4, path);
  ids_.sensor_linear_velocity = RequireSensor(m, "linear_velocity", mjSENS_FRAMELINVEL, 3, path);
  ids_.sensor_body_rates = RequireSensor(m, "body_rates", mjSENS_GYRO, 3, path);
  ids_.hover_key = Require(m, mjOBJ_KEY, "hover", "keyframe", path);

  rotor_.motor_constant = RequireNumeric(m, "motor_constant", 1, path)[0];
  rotor_.moment_constant = RequireNumeric(m, "moment_constant", 1, path)[0];
  rotor_.time_constant_up = RequireNumeric(m, "time_constant_up", 1, path)[0];
  rotor_.time_constant_down = RequireNumeric(m, "time_constant_down", 1, path)[0];
  rotor_.max_rot_velocity = RequireNumeric(m, "max_rot_velocity", 1, path)[0];
  rotor_.command_scale = RequireNumeric(m, "command_scale", 1, path)[0];
  rotor_.command_offset = RequireNumeric(m, "command_offset", 1, path)[0];
  rotor_drag_coefficient_ = RequireNumeric(m, "rotor_drag_coefficient", 1, path)[0];
  const mjtNum* drag = RequireNumeric(m, "body_drag", 3, path);
  body_drag_ = {drag[0], drag[1], drag[2]};
  const mjtNum* spin = RequireNumeric(m, "rotor_spin", 4, path);
  if (rotor_.motor_constant <= 0 || rotor_.moment_constant < 0 || rotor_.time_constant_up <= 0 ||
      rotor_.time_constant_down <= 0 || rotor_.max_rot_velocity <= 0) {
    throw ModelError(path + ": rotor constants must be positive");
  }

  // The rotor geometry the allocator assumes is read from the model, not restated.
  const Eigen::Vector3d com(m->body_ipos + 3 * ids_.body);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d site(m->site_pos + 3 * ids_.rotor_site[i]);
    geometry_.position_frd[i] = frames::FluToFrd(site - com);
    if (spin[i] != 1.0 && spin[i] != -1.0) {
      throw ModelError(path + ": numeric 'rotor_spin' values must be +1 or -1");
    }
    geometry_.spin[i] = static_cast<int>(spin[i]);
    // A rotor spinning counter-clockwise (seen from above) twists the body clockwise: the
    // actuator's yaw gear must be -spin * moment_constant, or the allocator's yaw is inverted.
    const mjtNum* gear = m->actuator_gear + 6 * ids_.actuator[i];
    const double expected = -spin[i] * rotor_.moment_constant;
    if (std::abs(gear[5] - expected) > 1e-9 || gear[2] != 1.0) {
      throw ModelError(path + ": actuator 'rotor" + std::to_string(i + 1) +
                       "' gear must be (0 0 1 0 0 " + std::to_string(expected) +
                       ") for its spin and moment_constant");
    }
  }
}

}  // namespace airpilot
