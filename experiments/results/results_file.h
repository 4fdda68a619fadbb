// Results file: RunRecords (config, seed, status, evaluation legs, training curves, stored
// flights) <-> one HDF5 file per sweep, the schema of docs/hdf5.md. Readable by h5py and
// pandas with no code of ours: tables are groups of equal-length columns with units.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/errors.h"
#include "envs/trajectory.h"
#include "experiments/hdf5/h5.h"
#include "experiments/run/evaluation.h"
#include "experiments/run/training_curves.h"

namespace airpilot {

inline constexpr int kResultsFormatVersion = 1;

// What the root of a results file says about the sweep it holds.
struct ResultsHeader {
  std::string sweep_id;  // hash of every run's resolved config, in order
  std::string sweep_name;
  std::string sweep_config_toml;  // the resolved sweep (base config + [sweep] table)
  std::string software_version;
  std::string git_commit;
  std::string shard;         // "i/N" for a shard file, "" for a whole sweep
  int64_t runs_planned = 0;  // runs of the whole sweep
};

// Whether a run finished with its results. Stored as the "status" attribute of its run group
// ("complete", "failed"), read and written only by ReadRunStatus and WriteRunStatus.
enum class RunStatus { kComplete, kFailed };

struct RunRecord {
  std::string id;     // stable: a hash of config_toml
  int64_t index = 0;  // position in the sweep's expansion
  RunStatus status = RunStatus::kFailed;
  std::string error;  // why it failed
  std::string controller;
  int64_t seed = 0;
  std::map<std::string, std::string> axes;  // swept key -> its value (TOML text)
  std::string config_toml;                  // fully resolved: rerunnable with `airpilot run`
  // The files the run read besides its config ("HASH NAME" lines: RunInputs::Text()), hashed
  // into the id; "" in files written before they were.
  std::string inputs;
  double wall_s = 0.0;  // the one field that differs between identical runs
  EvaluationResult evaluation;
  std::optional<TrainingCurves> training;  // for controllers that train a policy
  std::vector<Trajectory> trajectories;    // stored evaluation flights, by leg (episode) number
  std::vector<int> trajectory_legs;        // the evaluation episode each trajectory flew
};

// The "status" attribute of a run group (/runs/<id>): "complete" for kComplete, "failed" for
// kFailed; any stored value but "complete" reads as kFailed (a run without results).
RunStatus ReadRunStatus(const h5::Group& run_group);
void WriteRunStatus(h5::Group& run_group, RunStatus status);

void WriteHeader(h5::Group& root, const ResultsHeader& header);
// BadInputError naming the file if it is not a results file (or one of another format version).
ResultsHeader ReadHeader(const h5::Group& root);

// /runs/<id>: replaces a previous group of the same id.
void WriteRun(h5::Group& root, const RunRecord& run);
// Reads what a run group holds; with_data false reads only its attributes and config. A stored
// flight (or its name) that is damaged is a BadInputError naming the file and group.
RunRecord ReadRun(const h5::Group& run_group, bool with_data = true);
std::vector<std::string> RunIds(const h5::Group& root);  // sorted by index

// One trajectory group <-> a Trajectory (also used by missions and the renderer's reader).
void WriteTrajectory(h5::Group& parent, const std::string& name, const Trajectory& trajectory);
Trajectory ReadTrajectory(const h5::Group& group);

// Writes a complete results file through a temporary name and a rename: the file at `path`
// is always either absent, the previous complete file, or the new complete one.
// `extra`, if set, adds to the file before it is renamed (a mission's own group, say).
void WriteResultsFileAtomically(const std::string& path, const ResultsHeader& header,
                                const std::vector<RunRecord>& runs,
                                const std::function<void(h5::Group& root)>& extra = {});

// The header of a file that holds one run (`airpilot run`, `airpilot mission`): `sweep_id` (the
// hash of the run's id), `name`, the run's config, this build's version and commit.
ResultsHeader SingleRunHeader(const std::string& sweep_id, const std::string& name,
                              const std::string& config_toml);

// A file a command is about to create: BadInputError if it exists (nothing is ever
// overwritten) or its folder is missing or not writable.
void CheckNewOutputFile(const std::string& path);

// The software version and commit this binary was built from.
std::string SoftwareVersion();
std::string GitCommit();

}  // namespace airpilot
