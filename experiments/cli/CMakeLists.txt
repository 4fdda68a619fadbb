# The airpilot command: one file per subcommand.
airpilot_library(airpilot_cli
  SOURCES bench_command.cc cli_common.cc config_command.cc eval_command.cc flag_overrides.cc
      merge_command.cc metrics_command.cc mission_command.cc plan_command.cc render_command.cc
      report_command.cc run_command.cc sitl_command.cc sweep_command.cc train_command.cc
      worker_command.cc
  HEADERS cli_common.h flag_overrides.h run_command.h
  DEPS airpilot_sweep airpilot_results airpilot_run airpilot_config airpilot_render airpilot_sitl
      CLI11::CLI11 fmt::fmt spdlog::spdlog)
