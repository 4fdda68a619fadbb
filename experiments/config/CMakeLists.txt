# TOML configuration: loading, validation with positions, the schema of every section.
airpilot_library(airpilot_config
  SOURCES airframe_loader.cc config_error.cc config_loader.cc controllers.cc data_paths.cc edit_distance.cc env_registry.cc env_setup.cc
      markdown_writer.cc
      param_format.cc param_reader.cc param_snapshot.cc run_checks.cc set_argument.cc toml_parse.cc
      toml_writer.cc track_env_entry.cc
  HEADERS airframe_loader.h baseline_params.h config.h config_error.h config_loader.h controllers.h data_paths.h
      edit_distance.h env_registry.h env_setup.h
      markdown_writer.h param_format.h param_reader.h param_snapshot.h run_checks.h run_params.h
      run_render_params.h section.h set_argument.h toml_parse.h toml_writer.h track_env_entry.h
      train_params.h
  DEPS airpilot_envs airpilot_pendulum airpilot_track airpilot_ppo airpilot_render tomlplusplus::tomlplusplus
      fmt::fmt)
