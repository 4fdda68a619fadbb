# PPO (Stable-Baselines3's algorithm) on the env interface: Eigen only.
airpilot_library(airpilot_ppo
  SOURCES actor_critic.cc ppo_checkpoint.cc ppo_loss.cc ppo_params.cc ppo_trainer.cc
      rollout_buffer.cc running_mean_std.cc
  HEADERS actor_critic.h ppo_checkpoint.h ppo_loss.h ppo_params.h ppo_trainer.h rollout_buffer.h
      running_mean_std.h
  DEPS airpilot_nn airpilot_envcore airpilot_common Eigen3::Eigen)
