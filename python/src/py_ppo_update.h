// airpilot._core.ppo_update: one PPO update of our C++ trainer on a batch and weights handed in
// from Python -> its statistics, gradient and new weights. For the test that holds our update
// against SB3's on the same weights and batch (tests/python/test_ppo_update_parity.py).
// airpilot._core.PpoPolicy: a checkpoint of ours -> actions for observations, for scoring our
// PPO by SB3's protocol on the pendulum (scripts/pendulum_parity.py).
#pragma once

#include <pybind11/pybind11.h>

namespace airpilot::python {

void BindPpoUpdate(pybind11::module_& m);

}  // namespace airpilot::python
