// Airframe: the data of one models/airframes/NAME/ folder (its airframe.toml, read by
// experiments/config/airframe_loader.h) -> the names, rotor constants and mass sets the env takes
// from it. Plain data: nothing airframe-specific lives in C++ (models/airframes/README.md).
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "envs/control/motor_model.h"

namespace airpilot {

// The MJCF names the env needs ([names]).
struct AirframeNames {
  std::string body;
  std::string root_joint;
  std::string imu_site;
  std::array<std::string, 4> rotors;  // site and actuator of each rotor, PX4 motor order
  std::string hover_key;
  std::string camera;
};

// Another mass and principal inertia than the MJCF's ([mass_sets.NAME]).
struct MassSetData {
  double mass = 0.0;                                  // kg
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  // kg m^2, body FLU principal
};

struct Airframe {
  std::string name;       // the folder's name
  std::string folder;     // absolute, where the files were read
  std::string toml_path;  // folder/airframe.toml, for messages
  std::string mjcf;       // file name in folder: the drone alone (a scene's "airframe.xml")
  std::string scene;      // file name in folder: the airframe's own scene
  AirframeNames names;
  control::RotorParams rotor;
  double rotor_drag_coefficient = 0.0;                  // N s^2 / (m rad)
  std::array<int, 4> spin{};                            // +1 CCW, -1 CW seen from above
  Eigen::Vector3d body_drag = Eigen::Vector3d::Zero();  // N / (m/s)^2, body FLU
  std::map<std::string, MassSetData> mass_sets;
  // [px4] as (PARAM, its value as TOML text): the cascade's defaults, applied as a --set would be.
  std::vector<std::pair<std::string, std::string>> px4;

  std::string MjcfPath() const { return folder + "/" + mjcf; }
  std::string ScenePath() const { return folder + "/" + scene; }
};

// The name under which a scene includes the airframe flown (models/airframes/README.md).
inline constexpr const char* kAirframeInclude = "airframe.xml";

}  // namespace airpilot
