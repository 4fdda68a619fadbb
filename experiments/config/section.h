// A params struct's Describe() + Validate() -> Section -> the loader and writers, which know
// sections only by name, never the concrete structs.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "common/params.h"

namespace airpilot::config {

// One TOML table bound to the fields of one params struct. The ParamList holds pointers into
// that struct, so the struct must outlive the Section.
struct Section {
  std::string name;  // TOML table, e.g. "cascade" or "ppo"; a dot would nest tables ("a.b")
  ParamList params;  // from the struct's Describe()
  std::function<std::vector<ParamError>()> validate;  // cross-field checks, may be empty
};

}  // namespace airpilot::config
