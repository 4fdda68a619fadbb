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

PolicyFunction PythonPolicy(py::object policy, int obs_size, int act_size) {
  std::shared_ptr<py::object> held = HeldUnderGil(std::move(policy));
  return [held, obs_size, act_size](const float* observation, float* action) {
    py::gil_scoped_acquire gil;
    py::array_t<float> obs({1, obs_size});
    std::memcpy(obs.mutable_data(), observation, sizeof(float) * obs_size);
    auto out =
        py::cast<py::array_t<float, py::array::c_style | py::array::forcecast>>((*held)(obs));
    if (out.size() != act_size) {
      throw BadInputError("the policy returned " + std::to_string(out.size()) +
                          " values for one observation; expected " + std::to_string(act_size));
    }
    std::memcpy(action, out.data(), sizeof(float) * act_size);
  };
}

}  // namespace airpilot::python
