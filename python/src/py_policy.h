// A Python policy for the C++ evaluation: a callable (observations (1, n) float32 -> actions of
// 3 values) -> a PolicyFunction that takes the GIL for each call, so the evaluation itself runs
// with the GIL released. A wrong number of values raises BadInputError (ValueError).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>

#include "common/errors.h"
#include "experiments/run/policy_controller.h"

namespace airpilot::python {

// A Python object for C++ code that copies and drops it with the GIL released (the evaluation's
// controllers, a run's progress callback): copies of the shared_ptr touch no Python reference
// count, and the object is released under the GIL.
std::shared_ptr<pybind11::object> HeldUnderGil(pybind11::object object);

PolicyFunction PythonPolicy(pybind11::object policy, int observation_size, int action_size);
// The same for a callable that takes any number of rows (observations (rows, n) -> rows x 3
// values, row i's action from row i alone: SB3's predict): one call for episodes flown together.
BatchPolicyFunction PythonBatchPolicy(pybind11::object policy, int observation_size,
                                      int action_size);

}  // namespace airpilot::python
