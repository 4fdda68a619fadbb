// numpy <-> C++ for the bindings: rows and batch matrices copied into new arrays (the returned
// arrays are the caller's to keep), the env's spec as a dict, a step's info as a dict.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstring>
#include <string>
#include <vector>

#include "envs/airpilot_task.h"
#include "envs/core/env.h"
#include "envs/core/vector_env.h"
#include "envs/pendulum/pendulum_env.h"
#include "envs/track/track_task.h"
#include "experiments/results/record_fields.h"

namespace airpilot::python {

namespace py = pybind11;
using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

inline py::array_t<float> Row(const float* data, int n) {
  py::array_t<float> a(n);
  std::memcpy(a.mutable_data(), data, sizeof(float) * n);
  return a;
}

inline py::array_t<float> Matrix(const core::BatchMatrix& m) {
  py::array_t<float> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  std::memcpy(a.mutable_data(), m.data(), sizeof(float) * m.size());
  return a;
}

py::dict SpecDict(const core::EnvSpec& spec);

// A Clover step's flags, the episode's return and length so far, and, when a leg ended, its
// metrics as JSON (leg_json; the Python side parses it into info["leg"], docs/metrics.md). The
// pendulum reports nothing.
py::dict InfoDict(const StepInfo& info);
py::dict InfoDict(const pendulum::PendulumEnv::Info& info);
// The track task's: the flags, lap_done, and when the episode ended its metrics under "track".
py::dict InfoDict(const TrackStepInfo& info);

// A record as a dict of its metric table's fields (experiments/results/record_fields.h): the
// names of the HDF5 columns and docs/metrics.md.
template <class T>
py::dict FieldsDict(const std::vector<Field<T>>& fields, const T& record) {
  py::dict d;
  for (const Field<T>& f : fields) d[f.name.c_str()] = f.get(record);
  return d;
}

// "action must have shape (3,), got (2,)" unless `a` is one action of `size` values.
void CheckAction(const FloatArray& a, int size);

}  // namespace airpilot::python
