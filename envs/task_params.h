// TaskParams: the AirPilot task's targets, episode length, agent rate, observation and action
// modes; described into the config schema and validated there.
#pragma once

#include <string>
#include <vector>

#include "common/params.h"
#include "common/pid_gains.h"
#include "envs/gain_law.h"

namespace airpilot {

// The modes as enums: the strings stay the config schema's (TOML text and docs), the env parses
// them once at construction and never compares strings while it steps.
enum class ObservationSet { kPaper, kRich };  // "paper" | "rich"
// "gains" | "velocity" | "velocity_mps" | "position"
enum class ActionMode { kGains, kVelocity, kVelocityMps, kPosition };
enum class ActionSquash { kClip, kTanh };  // "clip" | "tanh"

struct TaskParams {
  double agent_rate_hz = 25.0;               // the paper's 0.04 s step
  int episode_steps = 1000;                  // agent steps; the paper ends every episode after 1000
  Vec3Param start = {0.0, 0.0, 1.0};         // m, ENU, hovering at reset
  Vec3Param first_target = {5.0, 5.0, 1.5};  // m, ENU, the paper's target
  bool random_targets = true;                // after a settle, a new target in the box
  Vec3Param target_box_min = {0.0, 0.0, 1.0};
  Vec3Param target_box_max = {6.0, 6.0, 2.5};
  double min_target_distance = 1.0;         // m, from the drone to the next random target
  double tolerance = 0.1;                   // m, "at the target"
  int settle_steps = 50;                    // agent steps inside tolerance that make a settle
  Vec3Param arena_min = {-5.0, -5.0, 0.0};  // m, leaving it terminates the episode
  Vec3Param arena_max = {15.0, 15.0, 6.0};
  double crash_tilt = 90.0;  // deg, tilt that terminates the episode
  double yaw = 0.0;          // rad, ENU yaw setpoint held during the task

  std::string observation = "paper";     // paper: (PE, dPE/dt, int PE); rich: vectors + attitude
  std::string action_mode = "gains";     // gains | velocity | velocity_mps | position
  std::string action_squash = "clip";    // clip | tanh: how a raw action maps into [-1, 1]
  double kp_min = 0.1, kp_max = 3.0;     // 1/s
  double ki_min = 0.0, ki_max = 0.2;     // 1/s^2
  double kd_min = 0.0, kd_max = 2.0;     // dimensionless (multiplies dPE/dt)
  double velocity_limit = 1.0;           // m/s, the limit L of Eq. 7 (the paper's 1)
  std::string velocity_norm = "vector";  // vector | per_axis: the two readings of Eq. 7
  // m s, magnitude limit of the error integral (anti-windup); 0 = unlimited (the paper names no
  // limit). It also bounds the paper observation's third entry, int PE.
  double integral_limit = 1.0;

  void Describe(ParamList& p);
  std::vector<ParamError> Validate() const;
  // Strictly inside the arena, as start and targets must be (a point on its face terminates).
  bool InsideArena(const Vec3Param& p) const;

  // The choices as enums. An unknown string maps to the default; the schema reports it.
  ObservationSet ObservationSetKind() const;
  ActionMode ActionModeKind() const;
  ActionSquash ActionSquashKind() const;
  VelocityNorm VelocityNormKind() const;

  static int ObservationSize(ObservationSet set) { return set == ObservationSet::kPaper ? 3 : 12; }
  int ObservationSize() const { return ObservationSize(ObservationSetKind()); }
  static constexpr int kActionSize = 3;
  // The gains mode's box, as the baselines encode their constant gains into it.
  PidGainBounds gain_bounds() const { return {{kp_min, ki_min, kd_min}, {kp_max, ki_max, kd_max}}; }
};

}  // namespace airpilot
