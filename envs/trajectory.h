// Trajectory: a DroneEnv after each agent step -> one sample of time, pose, velocity, target,
// gains, motor commands and wind (ENU / FLU, SI). What evaluation rollouts and missions record,
// what the HDF5 writer stores and what the renderer replays (qpos = position + attitude).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace airpilot {

class AirPilotTask;
template <typename T>
class DroneTaskEnv;
using DroneEnv = DroneTaskEnv<AirPilotTask>;  // envs/drone_env.h

struct TrajectorySample {
  double time_s = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            // m, world ENU
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            // m/s, world ENU
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FLU -> world ENU
  Eigen::Vector3d target = Eigen::Vector3d::Zero();              // m, world ENU
  Eigen::Vector3d gains = Eigen::Vector3d::Zero();               // Kp (1/s), Ki (1/s^2), Kd (1)
  Eigen::Vector4d motors = Eigen::Vector4d::Zero();              // commands in [0, 1], PX4 order
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();                // m/s, world ENU
};

struct Trajectory {
  std::string controller;                     // who flew it (for overlays and tables)
  std::vector<TrajectorySample> samples;      // one per agent step, the first after Reset
  std::vector<Eigen::Vector3d> planned_path;  // m, ENU; empty unless a planner gave one

  bool empty() const { return samples.empty(); }
};

// The env's true state now, as a sample.
TrajectorySample SampleOf(const DroneEnv& env);

}  // namespace airpilot
