# Sweeps: expansion into runs, the run executor, the scheduler, progress.
airpilot_library(airpilot_sweep
  SOURCES child_run.cc progress.cc results_commit.cc run_executor.cc sweep.cc sweep_bench.cc
      sweep_scheduler.cc
  HEADERS child_run.h progress.h results_commit.h run_executor.h sweep.h sweep_bench.h
      sweep_scheduler.h
  DEPS airpilot_results airpilot_run airpilot_config airpilot_render fmt::fmt spdlog::spdlog)
