# The env interface and its spec, the generic VecEnv over any env, the thread pool: Eigen only.
airpilot_library(airpilot_envcore
  SOURCES thread_pool.cc
  HEADERS env.h episode_tally.h task.h thread_pool.h vec_env.h vector_env.h
  DEPS airpilot_common Eigen3::Eigen Threads::Threads)
