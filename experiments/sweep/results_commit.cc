#include "experiments/sweep/results_commit.h"

#include <filesystem>

#include "experiments/hdf5/h5.h"

namespace airpilot {

namespace fs = std::filesystem;

void CommitRuns(const std::string& out, const ResultsHeader& header,
                const std::vector<FinishedPart>& parts, const std::vector<RunRecord>& failed) {
  const bool exists = fs::exists(out);
  h5::File f = exists ? h5::File::OpenForUpdate(out) : h5::File::Create(out);
  {
    h5::Group root = f.root();
    if (!exists) WriteHeader(root, header);
    h5::Group runs = root.OpenGroup("runs");
    for (const auto& [run, part] : parts) {
      h5::File pf = h5::File::OpenReadOnly(part);
      const h5::Group part_runs = pf.root().OpenGroup("runs");
      if (runs.Has(run->id)) runs.Remove(run->id);
      runs.CopyFrom(part_runs, run->id, run->id);
      // The sweep's view of the run: its place in the expansion and the values it took.
      h5::Group g = runs.OpenGroup(run->id);
      g.SetAttribute("index", int64_t{run->index});
      g.Remove("axes");
      h5::Group axes = g.CreateGroup("axes");
      for (const auto& [key, value] : run->axes) axes.SetAttribute(key, value);
    }
    for (const RunRecord& r : failed) WriteRun(root, r);
  }
  f.Commit();
}

}  // namespace airpilot
