#include "envs/task_params.h"

#include <cmath>

namespace airpilot {

void TaskParams::Describe(ParamList& p) {
  p.Add("agent_rate_hz", agent_rate_hz, "Hz", 1, 1000,
        "rate of agent steps; must divide the position-loop rate");
  p.Add("episode_steps", episode_steps, "steps", 1, 1e7, "agent steps before truncation");
  p.Add("start", start, "m", -1e3, 1e3, "ENU start position, hovering");
  p.Add("first_target", first_target, "m", -1e3, 1e3, "ENU first target of every episode");
  p.Add("random_targets", random_targets, "after a settle, draw the next target in the box");
  p.Add("target_box_min", target_box_min, "m", -1e3, 1e3, "ENU lower corner of random targets");
  p.Add("target_box_max", target_box_max, "m", -1e3, 1e3, "ENU upper corner of random targets");
  p.Add("min_target_distance", min_target_distance, "m", 0, 1e3,
        "minimum distance from the drone to a random target");
  p.Add("tolerance", tolerance, "m", 1e-4, 10, "distance that counts as at the target");
  p.Add("settle_steps", settle_steps, "steps", 1, 10000,
        "consecutive agent steps in tolerance that settle a leg (paper: 50)");
  p.Add("arena_min", arena_min, "m", -1e4, 1e4, "ENU lower corner; leaving it terminates");
  p.Add("arena_max", arena_max, "m", -1e4, 1e4, "ENU upper corner; leaving it terminates");
  p.Add("crash_tilt", crash_tilt, "deg", 1, 180, "tilt that terminates the episode");
  p.Add("yaw", yaw, "rad", -M_PI, M_PI, "ENU yaw setpoint");
  p.AddChoice("observation", observation, {"paper", "rich"},
              "paper: (PE, dPE/dt, int PE); rich: error, velocity, error integral, body z axis");
  p.AddChoice("action_mode", action_mode, {"gains", "velocity", "velocity_mps", "position"},
              "gains: (Kp, Ki, Kd) of Eq. 6; velocity: setpoint in [-1, 1] x velocity_limit; "
              "velocity_mps: setpoint in m/s, unbounded (PX4's MPC_*_VEL_MAX limit it); "
              "position: PX4 setpoint");
  p.AddChoice("action_squash", action_squash, {"clip", "tanh"},
              "map of a raw gains/velocity action into [-1, 1]");
  p.Add("kp_min", kp_min, "1/s", 0, 100, "Kp at action -1");
  p.Add("kp_max", kp_max, "1/s", 0, 100, "Kp at action +1");
  p.Add("ki_min", ki_min, "1/s^2", 0, 100, "Ki at action -1");
  p.Add("ki_max", ki_max, "1/s^2", 0, 100, "Ki at action +1");
  p.Add("kd_min", kd_min, "", 0, 100, "Kd at action -1");
  p.Add("kd_max", kd_max, "", 0, 100, "Kd at action +1");
  p.Add("velocity_limit", velocity_limit, "m/s", 0.01, 20,
        "magnitude limit of the normalised velocity (Eq. 7 uses 1)");
  p.AddChoice("velocity_norm", velocity_norm, {"vector", "per_axis"},
              "Eq. 7's V / (abs(V) + 1): vector = on the speed (direction kept, speed < L); "
              "per_axis = on each component (speed up to sqrt(3) L)");
  p.Add("integral_limit", integral_limit, "m s", 0, 1e4,
        "magnitude limit of the error integral and of the observed int PE; 0 = unlimited");
}

ObservationSet TaskParams::ObservationSetKind() const {
  return observation == "rich" ? ObservationSet::kRich : ObservationSet::kPaper;
}

ActionMode TaskParams::ActionModeKind() const {
  if (action_mode == "velocity") return ActionMode::kVelocity;
  if (action_mode == "velocity_mps") return ActionMode::kVelocityMps;
  if (action_mode == "position") return ActionMode::kPosition;
  return ActionMode::kGains;
}

VelocityNorm TaskParams::VelocityNormKind() const {
  return velocity_norm == "per_axis" ? VelocityNorm::kPerAxis : VelocityNorm::kVector;
}

ActionSquash TaskParams::ActionSquashKind() const {
  return action_squash == "tanh" ? ActionSquash::kTanh : ActionSquash::kClip;
}

bool TaskParams::InsideArena(const Vec3Param& p) const {
  for (int i = 0; i < 3; ++i) {
    if (p[i] <= arena_min[i] || p[i] >= arena_max[i]) return false;
  }
  return true;
}

std::vector<ParamError> TaskParams::Validate() const {
  std::vector<ParamError> errors;
  auto box_ok = [&](const Vec3Param& lo, const Vec3Param& hi, const char* key, const char* other) {
    for (int i = 0; i < 3; ++i) {
      if (lo[i] > hi[i]) {
        errors.push_back({key, "every component of the minimum must be <= the maximum", {other}});
        return;
      }
    }
  };
  box_ok(target_box_min, target_box_max, "target_box_min", "target_box_max");
  box_ok(arena_min, arena_max, "arena_min", "arena_max");
  auto inside_arena = [&](const Vec3Param& v, const char* key) {
    if (!InsideArena(v)) {
      errors.push_back(
          {key, "must lie inside the arena (arena_min, arena_max)", {"arena_min", "arena_max"}});
    }
  };
  inside_arena(start, "start");
  inside_arena(first_target, "first_target");
  inside_arena(target_box_min, "target_box_min");
  inside_arena(target_box_max, "target_box_max");
  if (kp_min > kp_max) errors.push_back({"kp_min", "must be <= kp_max", {"kp_max"}});
  if (ki_min > ki_max) errors.push_back({"ki_min", "must be <= ki_max", {"ki_max"}});
  if (kd_min > kd_max) errors.push_back({"kd_min", "must be <= kd_max", {"kd_max"}});
  if (settle_steps >= episode_steps) {
    errors.push_back({"settle_steps", "must be smaller than episode_steps", {"episode_steps"}});
  }
  return errors;
}

}  // namespace airpilot
