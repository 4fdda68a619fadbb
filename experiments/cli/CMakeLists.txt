# The airpilot command: one file per subcommand.
airpilot_library(airpilot_cli
  SOURCES bench_command.cc cli_common.cc config_command.cc controller_setup.cc eval_command.cc
      flag_overrides.cc fly_command.cc
      merge_command.cc metrics_command.cc mission_command.cc plan_command.cc render_command.cc
      report_command.cc run_command.cc sitl_command.cc sweep_command.cc train_command.cc
      worker_command.cc
  HEADERS cli_common.h controller_setup.h flag_overrides.h fly_command.h run_command.h
      stop_signals.h
  DEPS airpilot_sweep airpilot_results airpilot_run airpilot_config airpilot_render airpilot_sitl
      airpilot_fly
      CLI11::CLI11 fmt::fmt spdlog::spdlog)
