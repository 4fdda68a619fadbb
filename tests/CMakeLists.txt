# One GoogleTest binary per source folder; tests/<folder>/*_test.cc mirror <folder>/.
find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' shared headers, staged like a library's (they include only what their binary links).
airpilot_library(airpilot_test_support
  HEADERS support/airpilot_command.h support/allocation_counter.h support/field_list_check.h
      support/temp_dir.h
      envs/mujoco_test_support.h
      envs/render/render_test_support.h agents/planning/planning_test_support.h
      experiments/config/test_params.h mavlink/mavlink_test_support.h)
# Counts heap allocations for the "a stepping env allocates nothing" tests.
add_library(airpilot_allocation_counter STATIC support/allocation_counter.cc)
target_link_libraries(airpilot_allocation_counter PUBLIC airpilot_test_support)

function(airpilot_tests name)
  cmake_parse_arguments(ARG "COUNT_ALLOCATIONS" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} test_main.cc)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} airpilot_test_support GTest::gtest)
  if(ARG_COUNT_ALLOCATIONS)
    target_link_libraries(${name} PRIVATE
                          -Wl,--whole-archive airpilot_allocation_counter -Wl,--no-whole-archive)
  endif()
  target_compile_definitions(${name} PRIVATE AIRPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             AIRPILOT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(env "")
  if(AIRPILOT_SANITIZE AND name STREQUAL "render_test")
    # Mesa's OSMesa never frees its per-context buffers (tests/data/render/lsan_osmesa.supp).
    set(env ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/data/render/lsan_osmesa.supp")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ${env})
endfunction()

airpilot_tests(common_test DEPS airpilot_common
  SOURCES common/atomic_file_test.cc common/binary_io_test.cc common/output_lock_test.cc
      common/params_test.cc
      common/process_test.cc)
airpilot_tests(control_test COUNT_ALLOCATIONS DEPS airpilot_control
  SOURCES envs/control/acceleration_to_thrust_test.cc envs/control/attitude_control_test.cc
      envs/control/cascade_params_test.cc envs/control/cascade_test.cc
      envs/control/control_allocation_test.cc envs/control/fast_trig_test.cc
      envs/control/motor_model_test.cc
      envs/control/position_control_test.cc envs/control/rate_control_test.cc
      envs/control/velocity_control_test.cc)
airpilot_tests(envcore_test COUNT_ALLOCATIONS DEPS airpilot_envcore
  SOURCES envs/core/episode_tally_test.cc envs/core/thread_pool_test.cc envs/core/vec_env_test.cc)
airpilot_tests(disturbances_test COUNT_ALLOCATIONS DEPS airpilot_disturbances
  SOURCES envs/disturbances/disturbance_params_test.cc envs/disturbances/dryden_turbulence_test.cc
      envs/disturbances/motor_noise_test.cc envs/disturbances/no_allocation_test.cc
      envs/disturbances/sensor_model_test.cc envs/disturbances/wind_model_test.cc)
airpilot_tests(envs_test COUNT_ALLOCATIONS DEPS airpilot_envs
  SOURCES envs/airpilot_task_test.cc envs/cascade_flight_test.cc envs/drone_env_test.cc
      envs/quadrotor_model_test.cc envs/drone_vec_env_test.cc envs/drone_test.cc
      envs/env_state_io_test.cc envs/frames_test.cc envs/gain_law_test.cc envs/leg_metrics_test.cc
      envs/mujoco_errors_test.cc
      envs/reward_test.cc envs/step_state_test.cc)
airpilot_tests(track_test COUNT_ALLOCATIONS DEPS airpilot_track
  SOURCES envs/track/reference_path_test.cc envs/track/track_metrics_test.cc
      envs/track/track_params_test.cc envs/track/track_reward_test.cc
      envs/track/track_env_test.cc envs/track/track_task_test.cc)
airpilot_tests(pendulum_test DEPS airpilot_pendulum
  SOURCES envs/pendulum/pendulum_env_test.cc)
airpilot_tests(render_test DEPS airpilot_render
  SOURCES envs/render/frame_queue_test.cc envs/render/gl_backend_test.cc
      envs/render/render_outputs_test.cc envs/render/scene_renderer_test.cc
      envs/render/trajectory_replay_test.cc)
airpilot_tests(nn_test DEPS airpilot_nn
  SOURCES agents/nn/adam_test.cc agents/nn/gradient_clipping_test.cc agents/nn/mlp_test.cc
      agents/nn/orthogonal_init_test.cc)
airpilot_tests(ppo_test COUNT_ALLOCATIONS DEPS airpilot_ppo airpilot_pendulum
  SOURCES agents/ppo/actor_critic_test.cc agents/ppo/ppo_checkpoint_test.cc
      agents/ppo/ppo_loss_test.cc
      agents/ppo/ppo_params_test.cc agents/ppo/ppo_pendulum_learning_test.cc
      agents/ppo/ppo_trainer_test.cc agents/ppo/rollout_buffer_test.cc
      agents/ppo/running_mean_std_test.cc)
airpilot_tests(baselines_test DEPS airpilot_agents
  SOURCES agents/baselines/fixed_controllers_test.cc agents/baselines/gain_tuner_test.cc
      agents/baselines/paper_pid_controller_test.cc)
airpilot_tests(planning_test DEPS airpilot_planning
  SOURCES agents/planning/grid_astar_test.cc agents/planning/occupancy_grid_test.cc
      agents/planning/path_tools_test.cc agents/planning/planner_params_test.cc
      agents/planning/planner_test.cc)
# The shipped airframe folders (models/airframes/) as data, in bare MuJoCo.
airpilot_tests(airframes_test DEPS mujoco::mujoco
  SOURCES models/airframes/airframe_data_test.cc)
airpilot_tests(config_test DEPS airpilot_config
  SOURCES experiments/config/airframe_loader_test.cc experiments/config/config_loader_test.cc
      experiments/config/edit_distance_test.cc
      experiments/config/data_paths_test.cc experiments/config/env_registry_test.cc
      experiments/config/env_setup_test.cc
      experiments/config/toml_parse_test.cc
      experiments/config/toml_writer_test.cc
      experiments/config/controllers_test.cc experiments/config/run_checks_test.cc
      experiments/config/track_env_entry_test.cc experiments/config/airframe_flight_test.cc)
airpilot_tests(hdf5_test DEPS airpilot_hdf5
  SOURCES experiments/hdf5/h5_test.cc)
airpilot_tests(run_test DEPS airpilot_run
  SOURCES experiments/run/baselines_test.cc experiments/run/bench_test.cc
      experiments/run/env_memory_test.cc
      experiments/run/checkpoint_test.cc
      experiments/run/evaluation_test.cc
      experiments/run/mission_test.cc
      experiments/run/scene_obstacles_test.cc experiments/run/track_evaluation_test.cc
      experiments/run/training_test.cc)
airpilot_tests(results_test DEPS airpilot_results
  SOURCES experiments/results/report_test.cc experiments/results/results_file_test.cc
      experiments/results/statistics_test.cc experiments/results/json_writer_test.cc
      experiments/results/table_writer_test.cc)
airpilot_tests(sweep_test COUNT_ALLOCATIONS DEPS airpilot_sweep
  SOURCES experiments/sweep/run_inputs_test.cc experiments/sweep/sweep_scheduler_test.cc
      experiments/sweep/sweep_test.cc
      experiments/sweep/training_store_test.cc)
airpilot_tests(cli_test DEPS airpilot_cli
  SOURCES experiments/cli/cli_common_test.cc experiments/cli/cli_test.cc
      experiments/cli/flag_overrides_test.cc
      experiments/cli/plan_command_test.cc experiments/cli/train_cli_test.cc)

airpilot_tests(mavlink_test DEPS airpilot_mavlink
  SOURCES mavlink/codec_test.cc mavlink/link_test.cc mavlink/parser_test.cc
      mavlink/px4_endpoint_test.cc)
airpilot_tests(sitl_test DEPS airpilot_sitl
  SOURCES mavlink/sitl/sitl_vehicle_test.cc)
airpilot_tests(fly_test DEPS airpilot_fly
  SOURCES mavlink/fly/fly_control_test.cc)

# The codec against node-mavlink (npm, pinned in tests/mavlink/node/package-lock.json and
# installed there by scripts/setup.sh): the Node script drives mavlink_codec_tool.
add_executable(mavlink_codec_tool mavlink/mavlink_codec_tool.cc)
target_link_libraries(mavlink_codec_tool PRIVATE airpilot_mavlink airpilot_test_support)
add_test(NAME mavlink_node
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mavlink/node/run.sh check_codec.js
                 $<TARGET_FILE:mavlink_codec_tool>)
# A node-mavlink ground station against the PX4 endpoint, in real time over loopback.
add_test(NAME mavlink_node_endpoint
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mavlink/node/run.sh check_endpoint.js
                 $<TARGET_FILE:mavlink_codec_tool>)
# The same ground station against `airpilot sitl`, the drone flying.
add_test(NAME mavlink_node_sitl
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mavlink/node/run.sh check_endpoint.js
                 $<TARGET_FILE:airpilot>)
# A ground station on `airpilot sitl --gcs` while `airpilot fly` flies on the first link.
add_test(NAME mavlink_node_gcs
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mavlink/node/run.sh check_gcs.js
                 $<TARGET_FILE:airpilot>)
set_tests_properties(mavlink_node mavlink_node_endpoint mavlink_node_sitl mavlink_node_gcs
                     PROPERTIES TIMEOUT 300)

# The Python side (Debian's python3, not a virtualenv's): the analysis scripts, the HDF5 schema
# from h5py and pandas, sweeps under kills, the Slurm array (which starts a local Slurm and
# needs root), the generated scenes, the mutant list of scripts/mutants.sh and the layering rule.
# Once, in the plain build: they test the command and the tree, not the sanitizers.
if(NOT AIRPILOT_SANITIZE)
  # The reliability suite (full disks, corrupted files, hostile input: docs/reliability.md) runs
  # apart from the rest of tests/experiments, so that ctest -j runs the two side by side.
  set(reliability experiments/cli/test_full_disk.py experiments/cli/test_corrupt_files.py
      experiments/cli/test_bad_input.py)
  set(args_experiments "")
  foreach(file ${reliability})
    list(APPEND args_experiments --ignore=${PROJECT_SOURCE_DIR}/tests/${file})
    list(APPEND args_reliability ${PROJECT_SOURCE_DIR}/tests/${file})
  endforeach()
  foreach(suite analysis experiments models scripts tree)
    add_test(NAME pytest_${suite}
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/${suite}
                     ${args_${suite}}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(pytest_${suite} PROPERTIES TIMEOUT 1200
                         ENVIRONMENT "AIRPILOT_BIN=${PROJECT_BINARY_DIR}/bin/airpilot")
  endforeach()
  add_test(NAME pytest_reliability
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${args_reliability}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests)
  set_tests_properties(pytest_reliability PROPERTIES TIMEOUT 1200
                       ENVIRONMENT "AIRPILOT_BIN=${PROJECT_BINARY_DIR}/bin/airpilot")
  if(AIRPILOT_BUILD_PYTHON)
    # The Python package against Gymnasium and SB3 (../shared/pydeps, where it exists).
    add_test(NAME pytest_python
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(pytest_python PROPERTIES TIMEOUT 1200
                         ENVIRONMENT "AIRPILOT_PYTHON=${PROJECT_BINARY_DIR}/python;AIRPILOT_BIN=${PROJECT_BINARY_DIR}/bin/airpilot")
  endif()
endif()
