// `airpilot merge shard*.h5 --out results.h5`: shard files of one sweep -> one results file
// with every run, as the whole sweep would have written it; shards of different sweeps, and a
// run complete in two files with different data, are refused.
#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "common/errors.h"
#include "common/output_lock.h"
#include "experiments/cli/cli_common.h"
#include "experiments/hdf5/h5.h"
#include "experiments/hdf5/h5_tree.h"
#include "experiments/results/results_file.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
};

int RunMerge(const MergeOptions& o) {
  const OutputLock lock(o.out, "merge");
  if (fs::exists(o.out)) throw BadInputError(o.out + " exists (nothing was overwritten)");
  std::vector<h5::File> files;
  std::vector<ResultsHeader> headers;
  for (const std::string& path : o.inputs) {
    if (!fs::exists(path)) throw BadInputError(path + ": no such file");
    files.push_back(h5::File::OpenReadOnly(path));  // a damaged shard is refused here (exit 2)
    headers.push_back(ReadHeader(files.back().root()));
    if (headers.back().sweep_id != headers.front().sweep_id) {
      throw BadInputError(fmt::format(
          "{} is a shard of another sweep ({} '{}') than {} ({} '{}'); nothing was merged", path,
          headers.back().sweep_id, headers.back().sweep_name, o.inputs.front(),
          headers.front().sweep_id, headers.front().sweep_name));
    }
  }
  // Each run from the file that has it complete (a failed copy, the first, only if none is
  // complete). A run complete in two files must hold the same data in both, all but its wall_s
  // (docs/hdf5.md): two different results under one id are refused, naming both files.
  std::map<std::string, size_t> source;
  std::map<std::string, bool> source_complete;
  for (size_t f = 0; f < files.size(); ++f) {
    const h5::Group runs = files[f].root().OpenGroup("runs");
    for (const std::string& id : runs.Children()) {
      const bool complete = ReadRunStatus(runs.OpenGroup(id)) == RunStatus::kComplete;
      auto it = source.find(id);
      if (it == source.end()) {
        source[id] = f;
        source_complete[id] = complete;
      } else if (complete && !source_complete[id]) {
        it->second = f;
        source_complete[id] = true;
      } else if (complete) {
        const size_t first = it->second;
        const std::string difference = h5::FirstDifference(
            files[first].root().OpenGroup("runs").OpenGroup(id), runs.OpenGroup(id), {"wall_s"});
        if (!difference.empty()) {
          throw BadInputError(fmt::format(
              "run {} is in {} and in {} with different data (first at {}): one run, two "
              "results; leave one of the files out, or rerun the run; nothing was merged",
              id, o.inputs[first], o.inputs[f], difference));
        }
      }
    }
  }
  ResultsHeader header = headers.front();
  header.shard = "";
  {
    h5::File out = h5::File::Create(o.out);
    h5::Group root = out.root();
    WriteHeader(root, header);
    h5::Group runs = root.OpenGroup("runs");
    for (const auto& [id, f] : source) {
      const h5::Group shard_runs = files[f].root().OpenGroup("runs");
      // HDF5 copies chunks as stored, undecoded: read each run whole first, so a shard written
      // before seals whose data is damaged is refused too, naming the shard, run and dataset.
      h5::VerifyTree(shard_runs.OpenGroup(id));
      runs.CopyFrom(shard_runs, id, id);
    }
    out.Commit();
  }
  size_t complete = 0;
  for (const auto& [id, f] : source) {
    complete +=
        ReadRunStatus(files[f].root().OpenGroup("runs").OpenGroup(id)) == RunStatus::kComplete;
  }
  fmt::print("merged {} shard file(s) of sweep '{}' into {}: {} runs ({} complete) of {} planned\n",
             files.size(), header.sweep_name, o.out, source.size(), complete, header.runs_planned);
  if (static_cast<int64_t>(complete) < header.runs_planned) {
    fmt::print(stderr,
               "airpilot merge: {} of {} runs are missing or failed; rerun their shards with "
               "--resume and merge again\n",
               header.runs_planned - static_cast<int64_t>(complete), header.runs_planned);
  }
  return kExitOk;
}

}  // namespace

void RegisterMergeCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<MergeOptions>();
  CLI::App* cmd = app.add_subcommand("merge", "combine the shard files of one sweep");
  cmd->add_option("shards", options->inputs, "shard files (HDF5)")->required();
  cmd->add_option("--out", options->out, "merged results file")->required()->check(NonEmptyPath());
  cmd->callback([options, exit_code] {
    *exit_code = RunGuarded("merge", [&] { return RunMerge(*options); });
  });
}

}  // namespace airpilot
