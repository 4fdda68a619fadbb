// A sweep file and its chain of bases -> their [sweep] tables, later files overriding earlier ones
// key by key -> the plan's name, seeds, max_runs, [sweep.slurm] settings, axes and groups.
#pragma once

#include <toml++/toml.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "experiments/sweep/sweep.h"

namespace airpilot {

// The files of the base chain of `path`, each parsed, the base-most first (the config loader
// reports bad bases: the chain stops at one).
std::vector<std::pair<std::string, toml::table>> BaseChain(const std::string& path);

// The [sweep] tables of `path` and its bases (`chain`, BaseChain's) into plan's name, seeds,
// max_runs, slurm, axes and groups, through the config schema (experiments/config: [sweep] and
// [sweep.slurm] are sections; axes, groups and seeds TomlParams): config::ConfigError naming
// file:line:column and the key of every bad key or value (an unknown key with "did you mean").
void ReadSweepTables(const std::string& path,
                     const std::vector<std::pair<std::string, toml::table>>& chain,
                     SweepPlan& plan);

// Whether text holds a byte below 0x20 or 0x7f: a newline, a tab, an escape... (what must not go
// into a line of a script or a name).
bool HasControlCharacter(std::string_view text);

}  // namespace airpilot
