# The drone on MuJoCo, its task, and the VecEnv over it.
airpilot_library(airpilot_envs
  SOURCES aero_model.cc clover_env.cc clover_model.cc env_config.cc env_state_io.cc leg_metrics.cc
      reward.cc task_params.cc thread_pool.cc trajectory.cc vec_env.cc
  HEADERS aero_model.h clover_env.h clover_model.h env_config.h frames.h gain_law.h leg_metrics.h
      reward.h task_params.h thread_pool.h trajectory.h vec_env.h
  DEPS airpilot_control airpilot_disturbances mujoco::mujoco Threads::Threads)
