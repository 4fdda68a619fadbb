# Sweeps: expansion into runs, the run executor, the scheduler and its worker children, progress.
airpilot_library(airpilot_sweep
  SOURCES progress.cc results_commit.cc run_executor.cc run_worker.cc sweep.cc sweep_bench.cc
      run_config.cc run_inputs.cc shard.cc stable_id.cc sweep_reader.cc sweep_scheduler.cc
      sweep_writer.cc training_store.cc
  HEADERS progress.h results_commit.h run_config.h run_executor.h run_inputs.h run_worker.h shard.h
      stable_id.h sweep.h sweep_bench.h sweep_reader.h sweep_scheduler.h sweep_writer.h
      training_store.h
  DEPS airpilot_results airpilot_run airpilot_config airpilot_render fmt::fmt spdlog::spdlog)
