// airpilot._core: the C++ gym for Python. Config text + overrides -> validated configs (errors as
// ValueError with the command line's message) -> single envs, vectorised envs on the C++ thread
// pool, the C++ evaluation of a Python policy, and the SB3 run that writes a results file.
#include <mujoco/mujoco.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <string>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "envs/mujoco_errors.h"
#include "envs/quadrotor_model.h"
#include "experiments/config/config_error.h"
#include "py_config.h"
#include "py_envs.h"
#include "py_evaluate.h"
#include "py_ppo_update.h"
#include "py_sb3_run.h"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  using namespace airpilot;
  using namespace airpilot::python;
  // MuJoCo's errors as MuJoCoError (a std::runtime_error: RuntimeError), never its "Press Enter
  // to exit ..." on stdin and exit; warnings on stderr (envs/mujoco_errors.h).
  mju_user_error = ThrowMuJoCoError;
  mju_user_warning = PrintMuJoCoWarning;
  m.doc() = "The AirPilot gym's C++ core (use the airpilot package's functions, not this module)";
  // The command line's messages (RunGuarded): bad input (BadInputError, ConfigError and ModelError
  // among them) as ValueError; the rest, broken contracts included, as RuntimeError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const config::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError,
                      (std::string("invalid configuration:\n") + e.what()).c_str());
    } catch (const ModelError& e) {
      PyErr_SetString(PyExc_ValueError, (std::string("invalid model: ") + e.what()).c_str());
    } catch (const BadInputError& e) {
      PyErr_SetString(PyExc_ValueError, (std::string("invalid argument: ") + e.what()).c_str());
    } catch (const std::invalid_argument& e) {
      // A broken contract (a bug), not bad input: pybind11 alone would make it a ValueError.
      PyErr_SetString(PyExc_RuntimeError, (std::string("internal error: ") + e.what()).c_str());
    }
  });
  m.def("resolve_config", &ResolveConfig, py::arg("config"), py::arg("sets"));
  m.def("evaluate_json", &EvaluateJson, py::arg("policy"), py::arg("config"), py::arg("sets"),
        py::arg("controller"), py::arg("episodes"), py::arg("seed"), py::arg("targets"),
        py::arg("wind"));
  // The atomic writes' temporary names and their clean-up, for the SB3 snapshots (sb3_run.py).
  m.def("temp_name", &TempName, py::arg("path"));
  m.def("remove_dead_temps", py::overload_cast<const std::string&>(&RemoveDeadTemps),
        py::arg("path"));
  BindEnvs(m);
  BindSb3Run(m);
  BindPpoUpdate(m);
}
