// Airframe loader: model.airframe NAME (models/airframes/NAME through the data paths) or
// model.airframe_dir PATH -> the folder -> its airframe.toml, every key checked -> Airframe
// (envs/airframe.h). The format: models/airframes/README.md.
#pragma once

#include <string>
#include <vector>

#include "envs/airframe.h"
#include "envs/env_config.h"

namespace airpilot {

// Where the data paths look for model.airframe NAME: models/airframes/NAME.
inline constexpr const char* kAirframesFolder = "models/airframes";

// The names of the airframes in models/airframes of the working folder and the data folder,
// sorted, each once.
std::vector<std::string> KnownAirframes();

// The folder model.airframe_dir (when not empty; relative: from the config file that set it, the
// working folder, the data folder) or model.airframe names, absolute. ModelError (exit 2): an
// unknown name lists the known ones; a folder that is not there names every place tried.
std::string FindAirframeFolder(const ModelParams& model);

// The airframe.toml of `folder` read and checked: every key present, of its type and range, no
// unknown key, the MJCF and the scene there, [px4] keys that are [cascade] keys. ModelError
// naming airframe.toml and the key.
Airframe LoadAirframe(const std::string& folder);

// "models/airframes/NAME" or model.airframe_dir as the config names it: the prefix of the names
// under which the run inputs list the airframe's files (machine independent).
std::string AirframeName(const ModelParams& model);

}  // namespace airpilot
