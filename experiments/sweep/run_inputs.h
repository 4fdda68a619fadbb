// Run inputs: a run's model.path -> the files the run reads besides its config (the MJCF, every
// file it includes, recursively, and the mesh, texture, height-field and skin files it names,
// resolved as MuJoCo 2.2 resolves them: against the main model file's folder) -> the bytes of
// each hashed -> the text that, with the resolved config, makes the run id and the training
// store's key, so that editing a model file changes the ids of the runs that read it.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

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

// The inputs of a run whose model.path is `model_path` (relative: from the project root, as the
// model loader takes it). config::ConfigError naming model.path and the file when a file cannot
// be read.
RunInputs ReadRunInputs(const std::string& model_path);

// One read per model path (a sweep's runs mostly share one).
class RunInputsCache {
 public:
  const RunInputs& Of(const std::string& model_path);

 private:
  std::map<std::string, RunInputs> inputs_;
};

// The run id: 16 hex digits of FNV-1a 64 of the resolved config text followed by the inputs'
// Text().
std::string RunId(const std::string& config_toml, const RunInputs& inputs);

// A stored Text() back as (name, hash) pairs.
std::vector<std::pair<std::string, std::string>> ParseInputsText(const std::string& text);

}  // namespace airpilot
