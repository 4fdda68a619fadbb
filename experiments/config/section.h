// A params struct's Describe() + Validate() -> Section -> the loader and writers, which know
// sections only by name, never the concrete structs.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/params.h"
#include "experiments/config/param_reader.h"

namespace airpilot::config {

// A key whose value the typed kinds cannot describe (a sweep's axes: keys of the user's choosing
// holding arrays of values of any type; its seeds: a count or a list): the loader hands the value's
// node, with its source position, to `read` in each file that sets it (bases first), and reports
// the error read returns at the node the error names. Files only: --set refuses such a key, and
// ToToml leaves it out (its owner writes it).
struct TomlParam {
  std::string name;
  std::string doc;
  std::function<std::optional<ValueError>(const toml::node&)> read;
};

// A value that other keys' values imply (an airframe's [px4] parameter for [cascade]): arg is
// "section.key=value" as for --set; where names its source in messages.
struct ImpliedSet {
  std::string arg;
  std::string where;
};

// One TOML table bound to the fields of one params struct. The ParamList holds pointers into
// that struct, so the struct must outlive the Section.
struct Section {
  std::string name;  // TOML table, e.g. "cascade" or "ppo"; a dot would nest tables ("a.b")
  ParamList params;  // from the struct's Describe()
  std::function<std::vector<ParamError>()> validate;  // cross-field checks, may be empty
  // A check of one value that no range or choice list expresses (a name that goes into file
  // names): run on each value of a param of this section once its own checks pass; a message
  // (after "section.key: ") blames the value where it is written. May be empty.
  std::function<std::optional<std::string>(const Param&)> check = {};
  std::vector<TomlParam> toml_params = {};  // keys read by their owner's reader
  // False: left out of the resolved TOML (a task's own section while another task is chosen,
  // so that the configs of other tasks keep their text and run ids). Empty: always written.
  std::function<bool()> written = {};
  // After every input (files, sets, flags), the values this section's keys imply for keys that no
  // input set, applied and checked as a --set is. A BadInputError it throws is reported against
  // implied_key (with implied_related for the blame). May be empty.
  std::function<std::vector<ImpliedSet>()> implied = {};
  std::string implied_key;
  std::vector<std::string> implied_related = {};
};

}  // namespace airpilot::config
