#include "envs/quadrotor_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "envs/frames.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

// "SCENE" or "SCENE (airframe MJCF FILE)": where an element the airframe names should be.
std::string Where(const std::string& path, const Airframe& a) {
  return a.folder.empty() ? path : path + " (airframe MJCF " + a.MjcfPath() + ")";
}

int Require(const mjModel* m, mjtObj type, const std::string& name, const char* what,
            const std::string& where, const std::string& key) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) {
    throw ModelError(where + ": the model has no " + what + " named '" + name + "' (" + key + ")");
  }
  return id;
}

int RequireSensor(const mjModel* m, const char* name, mjtSensor type, int dim,
                  const std::string& where) {
  const int id = Require(m, mjOBJ_SENSOR, name, "sensor", where,
                         "the airframe format's sensor names, models/airframes/README.md");
  if (m->sensor_type[id] != type || m->sensor_dim[id] != dim) {
    throw ModelError(where + ": sensor '" + name + "' has the wrong type or dimension");
  }
  return m->sensor_adr[id];
}

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

// The airframe's MJCF as "airframe.xml" and AirframeVfsFiles under their own names.
std::unique_ptr<mjVFS, VfsDeleter> AirframeVfs(const std::string& path, const Airframe& a) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string mjcf = ReadMjcf(a);
  if (mj_makeEmptyFileVFS(vfs.get(), kAirframeInclude, static_cast<int>(mjcf.size())) != 0) {
    throw ModelError(a.MjcfPath() + ": cannot hold it in MuJoCo's VFS");
  }
  const int index = mj_findFileVFS(vfs.get(), kAirframeInclude);
  std::copy(mjcf.begin(), mjcf.end(), static_cast<char*>(vfs->filedata[index]));
  for (const std::string& name : AirframeVfsFiles(a, path)) {
    // MuJoCo 2.2 opens `filename` as it is (its `directory` goes unused) and stores its name
    // without folders.
    const std::string file = a.folder + "/" + name;
    const int r = mj_addFileVFS(vfs.get(), "", file.c_str());
    if (r == 1) throw ModelError(a.folder + ": too many files for MuJoCo's VFS");
    if (r < 0) throw ModelError(file + ": cannot read it");
  }
  return vfs;
}

}  // namespace

std::vector<std::string> AirframeVfsFiles(const Airframe& a, const std::string& main_path) {
  std::vector<std::string> names;
  std::error_code ec;
  const std::string main_name = fs::path(main_path).filename().string();
  for (const fs::directory_entry& e : fs::directory_iterator(a.folder, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file(ec) || name == "airframe.toml" || name == "README.md" ||
        name == a.scene || name == a.mjcf || name == main_name || name == kAirframeInclude) {
      continue;
    }
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string ReadMjcf(const Airframe& a) {
  std::ifstream in(a.MjcfPath(), std::ios::binary);
  if (!in)
    throw ModelError(a.toml_path + ": mjcf = \"" + a.mjcf + "\": cannot read " + a.MjcfPath());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

QuadrotorModel::QuadrotorModel(const std::string& path, const Airframe& airframe)
    : path_(path), airframe_(airframe) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ModelError(path + ": no such model file");
  }
  const Airframe& a = airframe_;
  char error[1024] = "";
  {
    const auto vfs = AirframeVfs(path, a);
    model_.reset(mj_loadXML(path.c_str(), vfs.get(), error, sizeof(error)));
  }
  if (!model_) {
    throw ModelError(Where(path, a) + ": cannot load MJCF: " + std::string(error));
  }
  const mjModel* m = model_.get();
  const std::string where = Where(path, a);
  const std::string names = a.toml_path + " [names] ";

  ids_.body = Require(m, mjOBJ_BODY, a.names.body, "body", where, names + "body");
  const int joint =
      Require(m, mjOBJ_JOINT, a.names.root_joint, "free joint", where, names + "root_joint");
  if (m->jnt_type[joint] != mjJNT_FREE || m->jnt_bodyid[joint] != ids_.body) {
    throw ModelError(where + ": joint '" + a.names.root_joint +
                     "' must be the free joint of body '" + a.names.body + "'");
  }
  ids_.qpos_adr = m->jnt_qposadr[joint];
  ids_.qvel_adr = m->jnt_dofadr[joint];
  ids_.imu_site = Require(m, mjOBJ_SITE, a.names.imu_site, "site", where, names + "imu_site");
  for (int i = 0; i < 4; ++i) {
    const std::string& name = a.names.rotors[i];
    ids_.rotor_site[i] = Require(m, mjOBJ_SITE, name, "site", where, names + "rotors");
    ids_.actuator[i] = Require(m, mjOBJ_ACTUATOR, name, "actuator", where, names + "rotors");
    const int id = ids_.actuator[i];
    if (m->actuator_trntype[id] != mjTRN_SITE || m->actuator_trnid[2 * id] != ids_.rotor_site[i]) {
      throw ModelError(where + ": actuator '" + name + "' must act on site '" + name + "'");
    }
  }
  ids_.sensor_position = RequireSensor(m, "position", mjSENS_FRAMEPOS, 3, where);
  ids_.sensor_attitude = RequireSensor(m, "attitude", mjSENS_FRAMEQUAT, 4, where);
  ids_.sensor_linear_velocity = RequireSensor(m, "linear_velocity", mjSENS_FRAMELINVEL, 3, where);
  ids_.sensor_body_rates = RequireSensor(m, "body_rates", mjSENS_GYRO, 3, where);
  ids_.hover_key = Require(m, mjOBJ_KEY, a.names.hover_key, "keyframe", where, names + "hover_key");
  Require(m, mjOBJ_CAMERA, a.names.camera, "camera", where, names + "camera");

  // The rotor geometry the allocator assumes is read from the model, not restated.
  const Eigen::Vector3d com(m->body_ipos + 3 * ids_.body);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d site(m->site_pos + 3 * ids_.rotor_site[i]);
    geometry_.position_frd[i] = frames::FluToFrd(site - com);
    geometry_.spin[i] = a.spin[i];
    // A rotor spinning counter-clockwise (seen from above) twists the body clockwise: the
    // actuator's yaw gear must be -spin * moment_constant, or the allocator's yaw is inverted.
    const mjtNum* gear = m->actuator_gear + 6 * ids_.actuator[i];
    const double expected = -a.spin[i] * a.rotor.moment_constant;
    if (std::abs(gear[5] - expected) > 1e-9 || gear[2] != 1.0) {
      std::ostringstream s;
      s << where << ": actuator '" << a.names.rotors[i] << "' has gear (" << gear[0] << " "
        << gear[1] << " " << gear[2] << " " << gear[3] << " " << gear[4] << " " << gear[5]
        << "), which must be (0 0 1 0 0 " << expected << ") for " << a.toml_path
        << " [rotor] moment_constant = " << a.rotor.moment_constant << " and spin[" << i
        << "] = " << a.spin[i];
      throw ModelError(s.str());
    }
  }
}

}  // namespace airpilot
