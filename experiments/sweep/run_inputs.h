// Run inputs: a run's [model] -> the files the run reads besides its config (the scene, every
// file it includes, recursively, and the mesh, texture, height-field and skin files it names,
// resolved as MuJoCo 2.2 resolves them: the airframe's files through its VFS, by name, first
// (models/airframes/README.md), else against the main model file's folder; then the airframe's
// airframe.toml) -> the bytes of
// each hashed -> the text that, with the resolved config, makes the run id and the training
// store's key, so that editing a model file changes the ids of the runs that read it.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/errors.h"
#include "envs/env_config.h"

namespace airpilot {

struct RunInput {
  // As the config names it: model.path for the model, and for the others model.path's folder
  // joined to the path the MJCF gives (machine independent, as the ids must be).
  std::string name;
  std::string path;  // where it was read on this machine
  std::string hash;  // StableId of its bytes
};

struct RunInputs {
  std::vector<RunInput> files;  // the model first, then the others in document order
  // "HASH NAME\n" per file: what the run id hashes after the config, and what the results file
  // stores with the run (docs/hdf5.md).
  std::string Text() const;
};

// The inputs of a run with this [model], resolved as the model loader resolves it
// (ResolveScenePath, FindAirframeFolder). config::ConfigError naming model.path and the file when
// a file cannot be read; ModelError when the model file or the airframe is nowhere.
RunInputs ReadRunInputs(const ModelParams& model);
// The same for model.path = model_path (ModelParams::folder = config_folder), the default airframe.
RunInputs ReadRunInputs(const std::string& model_path, const std::string& config_folder = "");

// One read per [model] (a sweep's runs mostly share one).
class RunInputsCache {
 public:
  const RunInputs& Of(const ModelParams& model);

 private:
  std::map<std::vector<std::string>, RunInputs> inputs_;
};

// The run id: 16 hex digits of FNV-1a 64 of the resolved config text followed by the inputs'
// Text().
std::string RunId(const std::string& config_toml, const RunInputs& inputs);

// A stored Text() back as (name, hash) pairs.
std::vector<std::pair<std::string, std::string>> ParseInputsText(const std::string& text);

// The first file of `stored` (a Text()) whose hash differs from the same name's in `now`, as
// "PATH changed since WHAT was made with it (its hash was H1, now H2; NAME as the config names
// it)", or "" when none did.
std::string ChangedInput(const std::string& stored, const RunInputs& now, const std::string& what);

// A training folder (`airpilot train --out`, `airpilot run --work-dir`) keeps the files its
// training read in <dir>/inputs.txt: before training into it, BadInputError naming the
// file when its checkpoint is to be resumed and a file changed since; then the record is
// (re)written. A folder without one (a checkpoint from before the record existed) is taken as
// it is.
void CheckTrainingInputs(const std::string& dir, bool resume, const RunInputs& inputs);

}  // namespace airpilot
