// airpilot.evaluate: a Python policy (or none, for the fixed controllers) + config + overrides ->
// the C++ evaluation of `airpilot eval` (same targets, metrics and gain schedule) -> the JSON
// text of `airpilot eval --json`.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

namespace airpilot::python {

std::string EvaluateJson(pybind11::object policy, const std::string& config_path,
                         std::vector<std::string> sets, const std::string& controller, int episodes,
                         uint64_t seed, const std::string& targets, double wind);

}  // namespace airpilot::python
