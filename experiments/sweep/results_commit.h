// Results commit: the sweep's results file + finished part files + failed runs -> a new results
// file that replaces the old one whole (a copy of it plus the new runs under a temporary name,
// then a rename), so a kill at any moment leaves every run committed so far readable.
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
// system throw; the temporary file is removed and the old results file stays.
void CommitRuns(const std::string& out, const ResultsHeader& header,
                const std::vector<FinishedPart>& parts, const std::vector<RunRecord>& failed);

}  // namespace airpilot
