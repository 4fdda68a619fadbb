# The airpilot Python package for Debian's /usr/bin/python3: pybind11 bindings of the env core,
# the config, the evaluation and the SB3 run (src/ -> airpilot/_core*.so) beside the package's
# Python files, in build/python/airpilot/ (PYTHONPATH=build/python).
set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
find_package(pybind11 2.10 CONFIG REQUIRED)
set(package_dir ${PROJECT_BINARY_DIR}/python/airpilot)
pybind11_add_module(airpilot_python MODULE
  src/core_module.cc src/py_arrays.cc src/py_config.cc src/py_envs.cc src/py_evaluate.cc
  src/py_policy.cc src/py_ppo_update.cc src/py_render.cc src/py_sb3_run.cc)
set_target_properties(airpilot_python PROPERTIES OUTPUT_NAME _core
                                                 LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(airpilot_python PRIVATE airpilot_sweep airpilot_results airpilot_run
                                              airpilot_config)
set(package_files __init__.py _env.py _vec_env.py _sb3.py sb3_run.py)
foreach(file ${package_files})
  configure_file(airpilot/${file} ${package_dir}/${file} COPYONLY)
endforeach()
# Installed where /usr/bin/python3 looks under a prefix (PREFIX/lib/python3/dist-packages, set
# PYTHONPATH to it for another prefix than /usr); the module finds PREFIX/share/airpilot from there.
install(TARGETS airpilot_python LIBRARY DESTINATION lib/python3/dist-packages/airpilot)
foreach(file ${package_files})
  install(FILES ${package_dir}/${file} DESTINATION lib/python3/dist-packages/airpilot)
endforeach()
