// Results commit: the sweep's results file + finished part files + failed runs -> a new results
// file that replaces the old one whole (a copy of it in memory plus the new runs, written under a
// temporary name, synced, verified, then renamed: h5::File::Commit), so a kill or a full disk at
// any moment leaves every run committed so far readable.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "experiments/results/results_file.h"
#include "experiments/sweep/sweep.h"

namespace airpilot {

struct FinishedPart {
  const PlannedRun* run;
  std::string part;  // its single-run HDF5 file
};

// Writes `header` when the results file does not exist yet. Throws what HDF5 and the file
// system throw (naming the file and the cause); the old results file then stays as it was.
void CommitRuns(const std::string& out, const ResultsHeader& header,
                const std::vector<FinishedPart>& parts, const std::vector<RunRecord>& failed);

}  // namespace airpilot
