cmake_minimum_required(VERSION 3.25)
project(airpilot VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(AIRPILOT_NATIVE "Compile for this CPU (-march=native); never on by default" OFF)
option(AIRPILOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AIRPILOT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AIRPILOT_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(AIRPILOT_NATIVE)
  add_compile_options(-march=native)
endif()
if(AIRPILOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2 REQUIRED)
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PNG REQUIRED)

# Every library folder globs its own sources so that adding a file needs no CMake edit.
function(airpilot_library name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc)
  if(srcs)
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARGN})
  else()  # headers only
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()

# The dependency rule: control laws know Eigen only; envs add MuJoCo; experiments add files/CLI.
# Dependency-free headers (RNG, params schema, binary I/O) and their few sources.
airpilot_library(airpilot_common common)
airpilot_library(airpilot_control envs/control airpilot_common Eigen3::Eigen)
airpilot_library(airpilot_disturbances envs/disturbances airpilot_common Eigen3::Eigen)
airpilot_library(airpilot_envs envs airpilot_control airpilot_disturbances mujoco::mujoco Threads::Threads)
airpilot_library(airpilot_agents agents/baselines airpilot_common Eigen3::Eigen)
# PPO: the network and optimiser, the PPO agent on them, and a pendulum to test it on.
airpilot_library(airpilot_nn agents/nn airpilot_common Eigen3::Eigen)
airpilot_library(airpilot_ppo agents/ppo airpilot_nn)
airpilot_library(airpilot_pendulum envs/pendulum airpilot_common Eigen3::Eigen)
# The 3D A* planner: Eigen only, the scene handed over as plain shapes.
airpilot_library(airpilot_planning agents/planning airpilot_common Eigen3::Eigen)
# Offscreen rendering: OSMesa by default (link -lOSMesa, not -lGL: MuJoCo 2.2 then finds
# OSMesa's GL functions itself); EGL is opened at run time with dlopen where a GPU exists.
airpilot_library(airpilot_render envs/render airpilot_envs OSMesa PNG::PNG ${CMAKE_DL_LIBS})
airpilot_library(airpilot_config experiments/config airpilot_envs tomlplusplus::tomlplusplus fmt::fmt)
airpilot_library(airpilot_hdf5 experiments/hdf5 HDF5::HDF5)
airpilot_library(airpilot_experiments experiments airpilot_config airpilot_agents airpilot_ppo
                 airpilot_pendulum airpilot_planning airpilot_render airpilot_hdf5
                 CLI11::CLI11 fmt::fmt spdlog::spdlog)

# The commit the binary is built from, stored in every results file.
add_custom_target(airpilot_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/airpilot_git_commit.h -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/airpilot_git_commit.h)
add_dependencies(airpilot_experiments airpilot_git_commit)
target_include_directories(airpilot_experiments PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(airpilot_experiments PRIVATE AIRPILOT_VERSION="${PROJECT_VERSION}")

add_executable(airpilot experiments/main/airpilot_main.cc)
target_link_libraries(airpilot PRIVATE airpilot_experiments)

# Where the shipped models live, for the command's defaults and the tests.
target_compile_definitions(airpilot_experiments PUBLIC AIRPILOT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

if(AIRPILOT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One test binary per source folder; tests/<folder>/*_test.cc mirror <folder>/.
  function(airpilot_tests name dir)
    file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${dir}/*_test.cc)
    if(NOT srcs)
      return()
    endif()
    add_executable(${name} ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_main.cc)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest)
    target_compile_definitions(${name} PRIVATE AIRPILOT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                                 AIRPILOT_BINARY_DIR="${CMAKE_BINARY_DIR}")
    set(env "")
    if(AIRPILOT_SANITIZE AND name STREQUAL "render_test")
      # Mesa's OSMesa never frees its per-context buffers (tests/data/render/lsan_osmesa.supp).
      set(env ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tests/data/render/lsan_osmesa.supp")
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ${env})
  endfunction()
  # Counts heap allocations for the "a stepping env allocates nothing" tests.
  add_library(airpilot_allocation_counter STATIC tests/support/allocation_counter.cc)
  target_include_directories(airpilot_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  airpilot_tests(common_test common airpilot_common)
  airpilot_tests(control_test envs/control airpilot_control)
  airpilot_tests(disturbances_test envs/disturbances airpilot_disturbances
                 -Wl,--whole-archive airpilot_allocation_counter -Wl,--no-whole-archive)
  airpilot_tests(envs_test envs airpilot_envs
                 -Wl,--whole-archive airpilot_allocation_counter -Wl,--no-whole-archive)
  airpilot_tests(config_test experiments/config airpilot_config)
  airpilot_tests(experiments_test experiments airpilot_experiments)
  airpilot_tests(baselines_test agents/baselines airpilot_agents)
  airpilot_tests(nn_test agents/nn airpilot_nn)
  airpilot_tests(ppo_test agents/ppo airpilot_ppo airpilot_pendulum
                 -Wl,--whole-archive airpilot_allocation_counter -Wl,--no-whole-archive)
  airpilot_tests(pendulum_test envs/pendulum airpilot_pendulum)
  airpilot_tests(planning_test agents/planning airpilot_planning)
  airpilot_tests(render_test envs/render airpilot_render)
  airpilot_tests(hdf5_test experiments/hdf5 airpilot_hdf5)
  # The Python side (Debian's python3, not a virtualenv's): the analysis scripts, the HDF5 schema
  # from h5py and pandas, sweeps under kills, and the Slurm array (which starts a local Slurm and
  # needs root). Once, in the plain build: they test the command, not the sanitizers.
  if(NOT AIRPILOT_SANITIZE)
    foreach(suite analysis experiments)
      add_test(NAME pytest_${suite}
               COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/${suite}
               WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
      set_tests_properties(pytest_${suite} PROPERTIES TIMEOUT 1200
                           ENVIRONMENT "AIRPILOT_BIN=${CMAKE_BINARY_DIR}/bin/airpilot")
    endforeach()
  endif()
endif()

if(AIRPILOT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(control_bench bench/control_laws_bench.cc)
  target_link_libraries(control_bench PRIVATE airpilot_control benchmark::benchmark_main)
  add_executable(ppo_bench bench/ppo_bench.cc)
  target_link_libraries(ppo_bench PRIVATE airpilot_ppo airpilot_pendulum benchmark::benchmark_main)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/planning_bench.cc)
    add_executable(planning_bench bench/planning_bench.cc)
    target_link_libraries(planning_bench PRIVATE airpilot_planning benchmark::benchmark_main)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/render_bench.cc)
    add_executable(render_bench bench/render_bench.cc)
    target_link_libraries(render_bench PRIVATE airpilot_render)
  endif()
endif()
