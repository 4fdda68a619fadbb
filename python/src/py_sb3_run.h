// Sb3Run: a run's config, loaded as `airpilot run` loads it -> the DroneVecEnv SB3 trains on,
// observed by the same CurvesRecorder as our PPO's runs (episodes, legs with the gains flown) ->
// SB3's updates and the periodic evaluations filed as they come -> EvaluateRun + WriteRunFile:
// the results file of an `airpilot run`, in the same schema. Driven by airpilot/sb3_run.py.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "experiments/config/env_setup.h"
#include "experiments/run/curves_recorder.h"
#include "experiments/sweep/run_inputs.h"
#include "py_envs.h"

namespace airpilot::python {

class Sb3Run {
 public:
  // Refuses (ValueError) an `out` that exists and a config that is not a Clover run.
  // config_folder: where the config's relative paths resolve ("" = the config file's folder).
  Sb3Run(const std::string& config_path, const std::string& out, int threads,
         const std::string& config_folder = "");
  ~Sb3Run();

  const std::string& config_toml() const { return toml_; }
  const std::string& id() const { return id_; }
  std::shared_ptr<DroneVector> vec_env() const { return vec_env_; }

  // One SB3 update: a dict of PpoStats' fields (docs/metrics.md, updates); missing ones are NaN.
  // The episodes and their mean return over the last 100 come from the recorded episodes.
  void AddUpdate(const pybind11::dict& stats);
  // The deterministic policy on config.train's evaluation episodes, flown together (policy:
  // observations (rows, n) -> rows x 3 actions, one call per agent step), filed at `timestep`;
  // returns the summary (effective_speed_mps, success_rate, mean_return).
  pybind11::dict Evaluate(pybind11::object policy, int64_t timestep);
  // The run's evaluation flown by `policy`, written to `out` with the training curves; calls
  // on_progress(phase, done, total) as `airpilot run --progress` prints it. Returns the summary.
  pybind11::dict Finish(pybind11::object policy, const std::string& videos_dir,
                        pybind11::object on_progress, double train_wall_s);

  // The run's training key in a training store (experiments/sweep/training_store.h): runs with
  // the same key train the same policy.
  std::string training_key() const;
  // The training curves so far, to / from a file beside an SB3 snapshot (written atomically; a
  // file of another training key is refused).
  void SaveCurves(const std::string& path) const;
  void LoadCurves(const std::string& path);

 private:
  RunConfig config_;
  std::string toml_, id_, out_;
  RunInputs inputs_;  // the model files, hashed into the id and the training key
  std::shared_ptr<const QuadrotorModel> model_;
  std::shared_ptr<DroneVecEnv> vec_;
  std::shared_ptr<DroneVector> vec_env_;
  TrainingCurves curves_;
  std::unique_ptr<CurvesRecorder> recorder_;  // observes vec_ (declared after it: dropped first)
};

void BindSb3Run(pybind11::module_& m);

}  // namespace airpilot::python
