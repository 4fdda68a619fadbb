// A read sweep plan -> its [sweep] table as TOML text (through the config's TOML writer): it
// parses, and re-expands to the same runs (the stored sweep config ends with it).
#pragma once

#include <string>

#include "experiments/sweep/sweep.h"

namespace airpilot {

// "\n[sweep]\n" with the plan's name, seeds and max_runs, then [sweep.axes] and each
// [sweep.groups.NAME].
std::string SweepTable(const SweepPlan& plan);

}  // namespace airpilot
