// Data paths: a relative path a config or a flag names (model.path, --scene) -> the folder of the
// config file that named it, then the working folder, then the data folder shipped with the
// binary -> the first place where it exists, or every place tried (for the error). The data folder
// is found from where the running code lives, never compiled in, so an install can move:
// PREFIX/share/airpilot after `cmake --install`; build/share/airpilot in a build tree (a link to
// the source tree that CMake makes at configure time).
#pragma once

#include <string>
#include <vector>

namespace airpilot {

// share/airpilot beside (or above, up to five levels) the file that holds this code: the command
// (/proc/self/exe) or the Python module (its shared object); "" when there is none.
std::string DataFolder();

struct DataPathSearch {
  std::string found;               // absolute and normalized; "" when no place has it
  std::vector<std::string> tried;  // the places looked at, in order
  // "no such file (tried A, B, C)"
  std::string NotFound() const;
};

// An absolute path is taken as it is (tried alone). An empty config_folder is skipped.
DataPathSearch FindDataPath(const std::string& path, const std::string& config_folder);

}  // namespace airpilot
