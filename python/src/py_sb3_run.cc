#include "py_sb3_run.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/binary_io.h"
#include "common/errors.h"
#include "experiments/config/controllers.h"
#include "experiments/results/results_file.h"
#include "experiments/run/checkpoint.h"
#include "experiments/run/env_memory.h"
#include "experiments/run/policy_baselines.h"
#include "experiments/run/training.h"
#include "experiments/sweep/run_config.h"
#include "experiments/sweep/run_executor.h"
#include "experiments/sweep/sweep.h"
#include "experiments/sweep/training_store.h"
#include "py_config.h"
#include "py_policy.h"

namespace airpilot::python {

namespace py = pybind11;

Sb3Run::Sb3Run(const std::string& config_path, const std::string& out, int threads,
               const std::string& config_folder)
    : out_(out) {
  config_ = LoadRunConfig(config_path, {}, Models(), toml_, config_folder);
  inputs_ = ReadRunInputs(config_.env.model);  // before the model is loaded
  id_ = RunId(toml_, inputs_);
  // An experiment run's env: the drone's legs (the entry's make_vec_env is the drone's VecEnv).
  const EnvEntry& env = config_.env_entry();
  if (env.evaluation != EvaluationKind::kLegs) {
    throw BadInputError(
        "train.learner = \"sb3\" runs train on the drone's legs (train.task = \"goto\", "
        "train.env = \"clover\"); this config has train.task = \"" +
        env.name + "\" (train.env = \"" + config_.train.env + "\")");
  }
  if (!FindController(config_.run.controller).needs_policy) {
    throw BadInputError("controller '" + config_.run.controller +
                        "' trains nothing: it needs no learner");
  }
  CheckNewOutputFile(out_);
  if (threads > 0) config_.env.vec_env.threads = threads;
  model_ = LoadModel(config_.env, Models());
  CheckVecEnvMemory(*model_, config_.env, config_.env.vec_env.num_envs);
  vec_ = std::make_shared<DroneVecEnv>(model_, config_.env);
  recorder_ = std::make_unique<CurvesRecorder>(*vec_, &curves_);
  vec_env_ = std::make_shared<DroneVector>(vec_);
}

Sb3Run::~Sb3Run() = default;

void Sb3Run::AddUpdate(const py::dict& stats) {
  const auto get = [&](const char* key) {
    return stats.contains(key) ? stats[key].cast<double>()
                               : std::numeric_limits<double>::quiet_NaN();
  };
  agents::PpoStats s;
  s.timesteps = stats["timesteps"].cast<int64_t>();
  s.iterations = static_cast<int64_t>(curves_.updates.size()) + 1;
  s.episodes = static_cast<int64_t>(curves_.episodes.size());
  const size_t window = std::min<size_t>(100, curves_.episodes.size());
  double sum_return = 0.0, sum_length = 0.0;
  for (size_t k = curves_.episodes.size() - window; k < curves_.episodes.size(); ++k) {
    sum_return += curves_.episodes[k].episode_return;
    sum_length += curves_.episodes[k].length;
  }
  s.mean_episode_return = window ? sum_return / window : std::numeric_limits<double>::quiet_NaN();
  s.mean_episode_length = window ? sum_length / window : std::numeric_limits<double>::quiet_NaN();
  s.policy_loss = get("policy_loss");
  s.value_loss = get("value_loss");
  s.entropy_loss = get("entropy_loss");
  s.entropy = -s.entropy_loss;
  s.loss = get("loss");
  s.approx_kl = get("approx_kl");
  s.clip_fraction = get("clip_fraction");
  s.explained_variance = get("explained_variance");
  s.std = get("std");
  s.grad_norm = get("grad_norm");
  curves_.updates.push_back(s);
}

namespace {

py::dict SummaryDict(const EvaluationSummary& s) { return FieldsDict(SummaryFields(), s); }

}  // namespace

py::dict Sb3Run::Evaluate(py::object policy, int64_t timestep) {
  // One SB3 forward per agent step for all the episodes still flying, not one per episode.
  const BatchPolicyFunction fn = PythonBatchPolicy(
      std::move(policy), config_.env.task.ObservationSize(), TaskParams::kActionSize);
  EvaluationSummary summary;
  {
    py::gil_scoped_release release;
    summary = EvaluatePolicy(fn, config_, model_).summary;
  }
  curves_.evaluations.push_back({timestep, summary});
  return SummaryDict(summary);
}

py::dict Sb3Run::Finish(py::object policy, const std::string& videos_dir, py::object on_progress,
                        double train_wall_s) {
  const auto start = std::chrono::steady_clock::now();
  // The evaluation episodes (and steady-state's search) fly together: one SB3 forward per agent
  // step for the episodes still flying, whose rows get what each gets alone (a batched forward of
  // SB3's small networks on one thread rounds as row by row does:
  // tests/python/test_sb3_run.py).
  const int obs_size = config_.env.task.ObservationSize();
  const BatchPolicyFunction batch = PythonBatchPolicy(policy, obs_size, TaskParams::kActionSize);
  const ControllerFactory factory = MakePolicyBaseline(
      config_.run.controller, PythonPolicy(std::move(policy), obs_size, TaskParams::kActionSize),
      config_, model_, batch);
  const bool flies_policy =
      FindController(config_.run.controller).build == ControllerBuild::kPolicy;
  RunOptions options;
  options.videos_dir = videos_dir;
  if (!on_progress.is_none()) {
    std::shared_ptr<py::object> held = HeldUnderGil(std::move(on_progress));
    options.on_progress = [held](const RunProgress& p) {
      py::gil_scoped_acquire gil;
      (*held)(p.phase, p.done, p.total);
    };
  }
  RunRecord record;
  {
    py::gil_scoped_release release;
    record = EvaluateRun(config_, toml_, factory, curves_, options, model_, &inputs_,
                         flies_policy ? batch : BatchPolicyFunction{});
    record.wall_s = train_wall_s +
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteRunFile(out_, toml_, record);
  }
  py::dict d = SummaryDict(record.evaluation.summary);
  d["id"] = record.id;
  d["controller"] = record.controller;
  d["seed"] = record.seed;
  d["wall_s"] = record.wall_s;
  return d;
}

std::string Sb3Run::training_key() const { return TrainingKeyId(toml_, inputs_.Text()); }

void Sb3Run::SaveCurves(const std::string& path) const {
  WriteCheckpointFile(path, toml_, [&](std::ostream& out) {
    BinaryWriter writer(out);
    curves_.Write(writer);
  });
}

void Sb3Run::LoadCurves(const std::string& path) {
  TrainingCurves curves;
  const std::string stored = ReadCheckpointFile(path, [&](std::istream& in) {
    BinaryReader reader(in);
    curves.Read(reader);
  });
  if (TrainingKeyText(stored) != TrainingKeyText(toml_)) {
    throw BadInputError(path + ": curves of another training");
  }
  curves_ = std::move(curves);
}

void BindSb3Run(py::module_& m) {
  py::class_<Sb3Run>(m, "Sb3Run")
      .def(py::init<const std::string&, const std::string&, int, const std::string&>(),
           py::arg("config"), py::arg("out"), py::arg("threads"), py::arg("config_folder") = "")
      .def_property_readonly("config_toml", &Sb3Run::config_toml)
      .def_property_readonly("id", &Sb3Run::id)
      .def_property_readonly("training_key", &Sb3Run::training_key)
      .def("save_curves", &Sb3Run::SaveCurves, py::arg("path"))
      .def("load_curves", &Sb3Run::LoadCurves, py::arg("path"))
      .def("vec_env", &Sb3Run::vec_env)
      .def("add_update", &Sb3Run::AddUpdate)
      .def("evaluate", &Sb3Run::Evaluate)
      .def("finish", &Sb3Run::Finish, py::arg("policy"), py::arg("videos_dir"),
           py::arg("on_progress"), py::arg("train_wall_s"));
}

}  // namespace airpilot::python
