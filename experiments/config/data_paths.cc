#include "experiments/config/data_paths.h"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <filesystem>

namespace airpilot {
namespace {

namespace fs = std::filesystem;

// The file that holds this code: the shared object for the Python module (as it was loaded:
// Python loads by absolute path), else the executable (the main program has no name of its own
// in the link map; argv[0] may be relative to a folder the process has left).
fs::path ThisBinary() {
  std::error_code ec;
  Dl_info info{};
  link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&DataFolder), &info, reinterpret_cast<void**>(&map),
              RTLD_DL_LINKMAP) != 0 &&
      map && map->l_name && *map->l_name) {
    const fs::path object = fs::weakly_canonical(map->l_name, ec);
    if (!ec) return object;
  }
  return fs::read_symlink("/proc/self/exe", ec);
}

}  // namespace

std::string DataFolder() {
  fs::path dir = ThisBinary().parent_path();
  // PREFIX/bin/airpilot; PREFIX/lib/python3/dist-packages/airpilot/_core.so; build/bin/airpilot;
  // build/python/airpilot/_core.so.
  for (int up = 0; up <= 5 && !dir.empty(); ++up) {
    std::error_code ec;
    const fs::path data = dir / "share" / "airpilot";
    if (fs::is_directory(data, ec)) return fs::weakly_canonical(data, ec).string();
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  return "";
}

std::string DataPathSearch::NotFound() const {
  std::string text = "no such file (tried ";
  for (size_t i = 0; i < tried.size(); ++i) text += (i ? ", " : "") + tried[i];
  return text + ")";
}

DataPathSearch FindDataPath(const std::string& path, const std::string& config_folder) {
  DataPathSearch search;
  const fs::path p(path);
  std::vector<fs::path> places;
  if (p.is_absolute()) {
    places.push_back(p);
  } else {
    if (!config_folder.empty()) places.push_back(fs::path(config_folder) / p);
    std::error_code ec;
    places.push_back(fs::absolute(p, ec));
    const std::string data = DataFolder();
    if (!data.empty()) places.push_back(fs::path(data) / p);
  }
  for (const fs::path& place : places) {
    const std::string normal = place.lexically_normal().string();
    if (std::find(search.tried.begin(), search.tried.end(), normal) != search.tried.end()) continue;
    search.tried.push_back(normal);
    std::error_code ec;
    if (search.found.empty() && fs::exists(place, ec)) search.found = normal;
  }
  return search;
}

}  // namespace airpilot
