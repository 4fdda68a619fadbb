# Sweeps: expansion into runs, the run executor, the scheduler and its worker children, progress.
airpilot_library(airpilot_sweep
  SOURCES progress.cc results_commit.cc run_executor.cc run_worker.cc sweep.cc sweep_bench.cc
      run_inputs.cc sweep_scheduler.cc training_store.cc
  HEADERS progress.h results_commit.h run_executor.h run_inputs.h run_worker.h sweep.h
      sweep_bench.h sweep_scheduler.h training_store.h
  DEPS airpilot_results airpilot_run airpilot_config airpilot_render fmt::fmt spdlog::spdlog)
