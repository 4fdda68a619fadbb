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
option(AIRPILOT_BUILD_PYTHON "Build the airpilot Python package (pybind11; not with sanitizers)" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(AIRPILOT_NATIVE)
  add_compile_options(-march=native)
endif()
if(AIRPILOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AIRPILOT_BUILD_PYTHON AND NOT AIRPILOT_SANITIZE)
  # The static libraries also go into the Python module, a shared object. Without semantic
  # interposition, calls within a library stay direct (and inlinable) as in a PIE executable.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2 REQUIRED)
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PNG REQUIRED)

# A library per folder, with its sources and headers listed in that folder's CMakeLists.txt.
# The dependency rule is enforced by the include paths: a library's headers are staged (as
# symlinks, under their repository paths) into a folder of its own, and a target sees only its
# own folder and those of the libraries it links. An include of a library the target does not
# link therefore fails to compile. tests/tree/test_layering.py checks the rule's table as well.
set(AIRPILOT_STAGE ${PROJECT_BINARY_DIR}/include)
file(REMOVE_RECURSE ${AIRPILOT_STAGE})  # a header removed from a list must not linger
function(airpilot_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;HEADERS;DEPS" ${ARGN})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(stage ${AIRPILOT_STAGE}/${name})
  foreach(h ${ARG_HEADERS})
    get_filename_component(dir ${stage}/${rel}/${h} DIRECTORY)
    file(MAKE_DIRECTORY ${dir})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${h} ${stage}/${rel}/${h} SYMBOLIC)
  endforeach()
  if(ARG_SOURCES)
    add_library(${name} STATIC ${ARG_SOURCES})
    set(scope PUBLIC)
  else()  # headers only
    add_library(${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(${name} ${scope} ${stage})
  target_link_libraries(${name} ${scope} ${ARG_DEPS})
endfunction()

# The layers, bottom up: common; envs/core (the env interface); control, disturbances, nn,
# ppo, baselines, planning (Eigen only); envs, pendulum (+ MuJoCo); render (+ OSMesa);
# experiments' rooms (+ files, CLI); mavlink (the codec and links: the standard library and POSIX).
add_subdirectory(common)
add_subdirectory(mavlink)
add_subdirectory(envs/core)
add_subdirectory(envs/control)
add_subdirectory(envs/disturbances)
add_subdirectory(agents/nn)
add_subdirectory(agents/ppo)
add_subdirectory(agents/baselines)
add_subdirectory(agents/planning)
add_subdirectory(envs)
add_subdirectory(envs/pendulum)
add_subdirectory(envs/track)
add_subdirectory(envs/render)
add_subdirectory(mavlink/sitl)
add_subdirectory(mavlink/fly)
add_subdirectory(experiments/config)
add_subdirectory(experiments/hdf5)
add_subdirectory(experiments/run)
add_subdirectory(experiments/results)
add_subdirectory(experiments/sweep)
add_subdirectory(experiments/cli)

# The commit the binary is built from, stored in every results file.
add_custom_target(airpilot_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
          -DOUT=${CMAKE_BINARY_DIR}/generated/airpilot_git_commit.h -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/airpilot_git_commit.h)
add_dependencies(airpilot_results airpilot_git_commit)
target_include_directories(airpilot_results PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(airpilot_results PRIVATE AIRPILOT_VERSION="${PROJECT_VERSION}")
# The data folder: relative model paths resolve (after the config's folder and the working
# folder) against share/airpilot beside the binary, found at run time (experiments/config/
# data_paths.h), so an install can move. In the build tree it holds links into the source tree;
# `cmake --install` copies the same layout to PREFIX/share/airpilot.
set(airpilot_data models experiments/configs analysis)
foreach(dir ${airpilot_data})
  get_filename_component(parent ${PROJECT_BINARY_DIR}/share/airpilot/${dir} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${dir} ${PROJECT_BINARY_DIR}/share/airpilot/${dir} SYMBOLIC)
endforeach()
install(DIRECTORY models/ DESTINATION share/airpilot/models)
install(DIRECTORY experiments/configs/ DESTINATION share/airpilot/experiments/configs)
install(DIRECTORY analysis/ DESTINATION share/airpilot/analysis
        PATTERN __pycache__ EXCLUDE)

if(AIRPILOT_BUILD_PYTHON AND NOT AIRPILOT_SANITIZE)
  add_subdirectory(python)
endif()

add_executable(airpilot experiments/cli/airpilot_main.cc)
target_link_libraries(airpilot PRIVATE airpilot_cli)
install(TARGETS airpilot RUNTIME DESTINATION bin)

if(AIRPILOT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(AIRPILOT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
