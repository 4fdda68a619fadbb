#include "py_ppo_update.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "agents/ppo/ppo_trainer.h"
#include "common/errors.h"
#include "experiments/run/training.h"
#include "py_arrays.h"
#include "py_config.h"

namespace airpilot::python {
namespace {

using Vector = Eigen::VectorXf;

agents::PpoParams Params(const std::vector<std::string>& sets) {
  return Load("", sets, /*needs_model=*/false).config.ppo;
}

// `sets` are ppo.* overrides; rows are n_steps * n_envs samples (row step * n_envs + env).
py::dict PpoUpdate(const std::vector<std::string>& sets, int observation_size, int action_size,
                   int n_envs, const Vector& parameters, const core::BatchMatrix& observations,
                   const core::BatchMatrix& actions, const Vector& log_probs,
                   const Vector& advantages, const Vector& returns, const Vector& values) {
  agents::PpoTrainer trainer(observation_size, action_size, n_envs, Params(sets));
  trainer.SetParameters(parameters);
  agents::RolloutBuffer& b = trainer.mutable_rollout();
  const int rows = b.size();
  if (observations.rows() != rows || actions.rows() != rows || log_probs.size() != rows ||
      advantages.size() != rows || returns.size() != rows || values.size() != rows) {
    throw BadInputError("ppo_update: every array needs n_steps * n_envs = " + std::to_string(rows) +
                        " rows");
  }
  b.observations = observations;
  b.actions = actions;
  b.log_probs = log_probs;
  b.advantages = advantages;
  b.returns = returns;
  b.values = values;
  const agents::PpoStats s = trainer.Update();
  py::dict d = FieldsDict(UpdateFields(), s);
  d["gradient"] = Vector(trainer.last_gradient());
  d["parameters"] = Vector(trainer.parameters());
  return d;
}

int ParameterCount(const std::vector<std::string>& sets, int observation_size, int action_size) {
  const agents::PpoParams p = Params(sets);
  return agents::MakeActorCriticLayout(
             {observation_size, action_size, p.hidden_size, p.hidden_layers, p.shared_trunk})
      .parameter_count;
}

// A policy of ours from a checkpoint (`airpilot train`'s final.ckpt): raw observations, one row
// each -> actions, the Gaussian means when deterministic, unclipped (clip them to the env's bounds
// as SB3's predict does). For scoring our PPO by the protocol SB3 is scored by
// (scripts/pendulum_parity.py).
py::array_t<float> PolicyAct(agents::PpoTrainer& policy, const FloatArray& observations,
                             bool deterministic) {
  const int obs = policy.layout().shape.observation_size;
  if (observations.ndim() != 2 || observations.shape(1) != obs) {
    throw BadInputError("observations must have shape (n, " + std::to_string(obs) + ")");
  }
  const core::BatchMatrix input =
      Eigen::Map<const core::BatchMatrix>(observations.data(), observations.shape(0), obs);
  return Matrix(policy.Act(input, deterministic));
}

}  // namespace

void BindPpoUpdate(py::module_& m) {
  m.def("ppo_update", &PpoUpdate, py::arg("sets"), py::arg("observation_size"),
        py::arg("action_size"), py::arg("n_envs"), py::arg("parameters"), py::arg("observations"),
        py::arg("actions"), py::arg("log_probs"), py::arg("advantages"), py::arg("returns"),
        py::arg("values"));
  m.def("ppo_parameter_count", &ParameterCount, py::arg("sets"), py::arg("observation_size"),
        py::arg("action_size"));
  py::class_<agents::PpoTrainer, std::shared_ptr<agents::PpoTrainer>>(m, "PpoPolicy")
      .def(py::init([](const std::string& path) { return LoadPolicy(path).policy; }),
           py::arg("checkpoint"))
      .def("act", &PolicyAct, py::arg("observations"), py::arg("deterministic") = true)
      .def_property_readonly("timesteps", &agents::PpoTrainer::timesteps);
}

}  // namespace airpilot::python
