#include "py_policy.h"

#include <pybind11/numpy.h>

#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/errors.h"

namespace airpilot::python {

namespace py = pybind11;

std::shared_ptr<py::object> HeldUnderGil(py::object object) {
  return std::shared_ptr<py::object>(new py::object(std::move(object)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
}

namespace {

// One call of the policy on `rows` observations, under the GIL.
void CallPolicy(const py::object& policy, const float* observations, int rows, int obs_size,
                int act_size, float* actions) {
  py::gil_scoped_acquire gil;
  py::array_t<float> obs({rows, obs_size});
  std::memcpy(obs.mutable_data(), observations, sizeof(float) * rows * obs_size);
  auto out = py::cast<py::array_t<float, py::array::c_style | py::array::forcecast>>(policy(obs));
  if (out.size() != static_cast<py::ssize_t>(rows) * act_size) {
    throw BadInputError("the policy returned " + std::to_string(out.size()) + " values for " +
                        (rows == 1 ? "one observation" : std::to_string(rows) + " observations") +
                        "; expected " + std::to_string(rows * act_size));
  }
  std::memcpy(actions, out.data(), sizeof(float) * rows * act_size);
}

}  // namespace

PolicyFunction PythonPolicy(py::object policy, int obs_size, int act_size) {
  std::shared_ptr<py::object> held = HeldUnderGil(std::move(policy));
  return [held, obs_size, act_size](const float* observation, float* action) {
    CallPolicy(*held, observation, 1, obs_size, act_size, action);
  };
}

BatchPolicyFunction PythonBatchPolicy(py::object policy, int obs_size, int act_size) {
  std::shared_ptr<py::object> held = HeldUnderGil(std::move(policy));
  return [held, obs_size, act_size](const float* observations, int rows, float* actions) {
    CallPolicy(*held, observations, rows, obs_size, act_size, actions);
  };
}

}  // namespace airpilot::python
