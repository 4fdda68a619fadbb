// Flags that stand for config keys (eval's --wind is disturbances.wind_speed_max) -> overrides
// that the config loader applies after the --set ones and checks exactly like them (the key's
// type, finiteness and range, then the cross-key checks). So a flag obeys its key's rules, which
// live once, in the key's Param, and every message names the flag as typed ("--wind nan: ...").
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "experiments/config/config_loader.h"

namespace airpilot {

class FlagOverrides {
 public:
  explicit FlagOverrides(const CLI::App& command) : command_(command) {}

  // When --flag was given: key=TEXT for each key (one flag may stand for several keys, as train's
  // --seed does), TEXT as typed, "[x, y, z]" for a flag of three values (x,y,z). CLI11 converts
  // nothing (register such flags without a typed variable), so every check is the key's. Returns
  // whether the flag was given.
  bool Add(const std::string& flag, const std::vector<std::string>& keys);

  // "section.key=value" that the command derives from a flag (--wind M also means wind_mode =
  // random_heading), named in messages by where ("--wind 3").
  void AddDerived(const std::string& where, const std::string& arg);

  // "--wind nan": how messages name a given flag.
  std::string Named(const std::string& flag) const;

  const std::vector<config::Override>& list() const { return overrides_; }

 private:
  const CLI::App& command_;
  std::vector<config::Override> overrides_;
};

}  // namespace airpilot
