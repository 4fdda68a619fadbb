# The drone on MuJoCo, its task, and the VecEnv over it.
airpilot_library(airpilot_envs
  SOURCES aero_model.cc airpilot_task.cc drone_env.cc quadrotor_model.cc drone.cc env_config.cc
      leg_metrics.cc mujoco_errors.cc reward.cc step_state.cc task_agent_io.cc
      task_params.cc trajectory.cc
  HEADERS aero_model.h airframe.h airpilot_task.h drone_env.h quadrotor_model.h drone_vec_env.h drone.h env_config.h
      frames.h gain_law.h leg_metrics.h mujoco_errors.h reward.h step_state.h task_agent_io.h
      task_params.h trajectory.h
  DEPS airpilot_envcore airpilot_control airpilot_disturbances mujoco::mujoco Threads::Threads)
