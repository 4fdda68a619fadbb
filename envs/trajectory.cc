#include "envs/trajectory.h"

#include "envs/drone_env.h"

namespace airpilot {

TrajectorySample SampleOf(const DroneEnv& env) {
  TrajectorySample s;
  s.time_s = env.time();
  s.position = env.position();
  s.velocity = env.velocity();
  s.attitude = env.attitude();
  s.target = env.target();
  const PidGains& g = env.task_state().gains;
  s.gains = {g.kp, g.ki, g.kd};
  s.motors = env.cascade_outputs().motors;
  s.wind = env.drone_state().wind_velocity;
  return s;
}

}  // namespace airpilot
