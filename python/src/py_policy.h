// A Python policy for the C++ evaluation: a callable (observations (1, n) float32 -> actions of
// 3 values) -> a PolicyFunction that takes the GIL for each call, so the evaluation itself runs
// with the GIL released. A wrong number of values raises std::invalid_argument (ValueError).
#pragma once

#include <pybind11/pybind11.h>

#include "experiments/run/policy_controller.h"

namespace airpilot::python {

PolicyFunction PythonPolicy(pybind11::object policy, int observation_size, int action_size);

}  // namespace airpilot::python
