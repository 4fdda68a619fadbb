# One run's pieces: training, evaluation, flights, missions, baselines, checkpoints.
find_package(ZLIB REQUIRED)  # the CRC-32 of checkpoints
airpilot_library(airpilot_run
  SOURCES baselines.cc bench.cc checkpoint.cc curves_recorder.cc env_memory.cc evaluation.cc
      evaluation_report.cc flight.cc mission.cc policy_baselines.cc scene_obstacles.cc training.cc
      training_curves.cc track_evaluation.cc
  HEADERS baselines.h bench.h checkpoint.h curves_recorder.h env_memory.h evaluation.h evaluation_report.h
      flight.h mission.h policy_baselines.h policy_controller.h scene_obstacles.h training.h
      training_curves.h track_evaluation.h
  DEPS airpilot_config airpilot_agents airpilot_planning airpilot_ppo airpilot_envs airpilot_track
      ZLIB::ZLIB)
