#include "experiments/config/airframe_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "common/atomic_file.h"
#include "envs/control/cascade_params.h"
#include "envs/quadrotor_model.h"
#include "experiments/config/data_paths.h"
#include "experiments/config/toml_parse.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

// airframe.toml read strictly: each key taken is remembered, so that what is left is unknown.
class AirframeToml {
 public:
  AirframeToml(const toml::table& root, std::string path) : root_(root), path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    throw ModelError(path_ + ": " + key + ": " + message);
  }

  const toml::node& Node(const std::string& table, const std::string& key,
                         const std::string& what) {
    const std::string shown = Shown(table, key);
    const toml::node* node = nullptr;
    if (table.empty()) {
      node = root_.get(key);
    } else if (const toml::table* t = root_.get_as<toml::table>(table)) {
      node = t->get(key);
    }
    if (!node) Fail(shown, "missing (" + what + "; models/airframes/README.md)");
    taken_.insert(table.empty() ? key : table + "." + key);
    return *node;
  }

  std::string String(const std::string& table, const std::string& key, const std::string& what) {
    const toml::node& n = Node(table, key, what);
    const auto v = n.value_exact<std::string>();
    if (!v || v->empty()) Fail(Shown(table, key), "must be a non-empty string (" + what + ")");
    return *v;
  }

  // A finite number (an integer is taken too) in [lo, hi]; inf only where allow_inf.
  double Number(const std::string& table, const std::string& key, const std::string& unit,
                double lo, bool lo_open, bool allow_inf = false) {
    return NumberOf(Node(table, key, "a number, " + unit), Shown(table, key), unit, lo, lo_open,
                    allow_inf);
  }

  double NumberOf(const toml::node& n, const std::string& shown, const std::string& unit, double lo,
                  bool lo_open, bool allow_inf = false) const {
    const std::optional<double> v =
        n.is_integer() ? std::optional<double>(static_cast<double>(*n.value<int64_t>()))
                       : n.value_exact<double>();
    if (!v) Fail(shown, "must be a number (" + unit + ")");
    const bool finite_ok = std::isfinite(*v) || (allow_inf && *v == INFINITY);
    if (!finite_ok || (lo_open ? !(*v > lo) : !(*v >= lo))) {
      Fail(shown, fmt::format("{} must be {} {}{}", *v, lo_open ? ">" : ">=", lo,
                              allow_inf ? " (or inf)" : ", finite"));
    }
    return *v;
  }

  template <size_t N>
  std::array<const toml::node*, N> Array(const std::string& table, const std::string& key,
                                         const std::string& what) {
    const toml::node& n = Node(table, key, what);
    const toml::array* a = n.as_array();
    if (!a || a->size() != N) Fail(Shown(table, key), fmt::format("must be {} ({})", what, N));
    std::array<const toml::node*, N> out{};
    for (size_t i = 0; i < N; ++i) out[i] = a->get(i);
    return out;
  }

  // The keys of root and its tables that were not taken; the tables given are taken whole.
  void RefuseUnknown(const std::set<std::string>& whole_tables) const {
    for (const auto& [key, node] : root_) {
      const std::string k(key.str());
      if (whole_tables.count(k)) continue;
      if (const toml::table* t = node.as_table()) {
        for (const auto& [inner, unused] : *t) {
          const std::string q = k + "." + std::string(inner.str());
          if (!taken_.count(q)) Fail(Shown(k, std::string(inner.str())), "unknown key");
        }
      } else if (!taken_.count(k)) {
        Fail(k, "unknown key");
      }
    }
  }

  static std::string Shown(const std::string& table, const std::string& key) {
    return table.empty() ? key : "[" + table + "] " + key;
  }

 private:
  const toml::table& root_;
  std::string path_;
  std::set<std::string> taken_;
};

// The file names an airframe names: plain names in its folder.
void RequireFileIn(AirframeToml& t, const std::string& key, const std::string& name,
                   const std::string& folder) {
  if (fs::path(name).filename().string() != name) {
    t.Fail(key, "\"" + name + "\" must be a file name in the airframe's folder, without folders");
  }
  std::error_code ec;
  if (!fs::is_regular_file(fs::path(folder) / name, ec)) {
    t.Fail(key, "\"" + name + "\": no such file " + (fs::path(folder) / name).string());
  }
}

// The TOML text of a [px4] value for a --set of the [cascade] key it names.
std::string Px4Value(AirframeToml& t, const Param& p, const toml::node& n) {
  const std::string shown = "[px4] " + p.name;
  switch (p.kind) {
    case ParamKind::kBool:
      if (!n.is_boolean()) t.Fail(shown, "must be true or false");
      return *n.value<bool>() ? "true" : "false";
    case ParamKind::kInt:
      if (!n.is_integer()) t.Fail(shown, "must be an integer");
      return std::to_string(*n.value<int64_t>());
    case ParamKind::kDouble:
      return fmt::format("{}", t.NumberOf(n, shown, p.unit, -INFINITY, false));
    default:
      t.Fail(shown,
             "is not a PX4 parameter of the cascade (px4_version and the loop rates are "
             "[cascade] keys of a config, not of an airframe)");
  }
}

}  // namespace

std::vector<std::string> KnownAirframes() {
  std::set<std::string> names;
  std::vector<fs::path> places;
  std::error_code ec;
  places.push_back(fs::absolute(kAirframesFolder, ec));
  const std::string data = DataFolder();
  if (!data.empty()) places.push_back(fs::path(data) / kAirframesFolder);
  for (const fs::path& place : places) {
    for (const fs::directory_entry& e : fs::directory_iterator(place, ec)) {
      if (fs::is_regular_file(e.path() / "airframe.toml", ec)) {
        names.insert(e.path().filename().string());
      }
    }
  }
  return {names.begin(), names.end()};
}

std::string FindAirframeFolder(const ModelParams& model) {
  if (!model.airframe_dir.empty()) {
    const DataPathSearch search = FindDataPath(model.airframe_dir, model.airframe_folder);
    std::error_code ec;
    if (search.found.empty() || !fs::is_directory(search.found, ec)) {
      throw ModelError(
          "model.airframe_dir = \"" + model.airframe_dir +
          "\": " + (search.found.empty() ? search.NotFound() : search.found + " is not a folder"));
    }
    return search.found;
  }
  const std::vector<std::string> known = KnownAirframes();
  std::string list;
  for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
  const std::string& name = model.airframe;
  const bool plain =
      !name.empty() && fs::path(name).filename().string() == name && name != "." && name != "..";
  const DataPathSearch search =
      plain ? FindDataPath(std::string(kAirframesFolder) + "/" + name, "") : DataPathSearch{};
  std::error_code ec;
  if (search.found.empty() || !fs::is_regular_file(fs::path(search.found) / "airframe.toml", ec)) {
    throw ModelError("unknown airframe '" + name + "'; known airframes: " +
                     (list.empty() ? "none" : list) + " (folders of " + kAirframesFolder +
                     " with an airframe.toml; model.airframe_dir names a folder of your own)");
  }
  return search.found;
}

std::string AirframeName(const ModelParams& model) {
  return model.airframe_dir.empty() ? std::string(kAirframesFolder) + "/" + model.airframe
                                    : fs::path(model.airframe_dir).lexically_normal().string();
}

Airframe LoadAirframe(const std::string& folder) {
  Airframe a;
  a.folder = fs::path(folder).lexically_normal().string();
  while (a.folder.size() > 1 && a.folder.back() == '/') a.folder.pop_back();
  a.name = fs::path(a.folder).filename().string();
  a.toml_path = a.folder + "/airframe.toml";
  std::error_code ec;
  if (!fs::is_regular_file(a.toml_path, ec)) {
    throw ModelError(a.toml_path +
                     ": no such file (an airframe folder holds one; "
                     "models/airframes/README.md)");
  }
  std::string text;
  try {
    text = ReadFileBytes(a.toml_path);
  } catch (const std::exception& e) {
    throw ModelError(a.toml_path + ": cannot read it: " + e.what());
  }
  toml::table root;
  try {
    root = config::ParseToml(text, a.toml_path);
  } catch (const toml::parse_error& e) {
    throw ModelError(fmt::format("{}:{}:{}: {}", a.toml_path, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  AirframeToml t(root, a.toml_path);
  a.mjcf = t.String("", "mjcf", "the drone's MJCF, a file name in this folder");
  RequireFileIn(t, "mjcf", a.mjcf, a.folder);
  a.scene = t.String("", "scene", "the airframe's own scene, a file name in this folder");
  RequireFileIn(t, "scene", a.scene, a.folder);

  AirframeNames& n = a.names;
  n.body = t.String("names", "body", "the drone's body");
  n.root_joint = t.String("names", "root_joint", "its free joint");
  n.imu_site = t.String("names", "imu_site", "the sensors' site");
  const auto rotors = t.Array<4>("names", "rotors", "a list of rotor site names");
  for (int i = 0; i < 4; ++i) {
    const auto v = rotors[i]->value_exact<std::string>();
    if (!v || v->empty()) t.Fail("[names] rotors", "must be 4 non-empty strings");
    n.rotors[i] = *v;
  }
  n.hover_key = t.String("names", "hover_key", "the hover keyframe");
  n.camera = t.String("names", "camera", "the drone's own camera");

  control::RotorParams& r = a.rotor;
  r.motor_constant = t.Number("rotor", "motor_constant", "N/(rad/s)^2", 0.0, true);
  r.moment_constant = t.Number("rotor", "moment_constant", "m", 0.0, false);
  r.time_constant_up = t.Number("rotor", "time_constant_up", "s", 0.0, true);
  r.time_constant_down = t.Number("rotor", "time_constant_down", "s", 0.0, true);
  r.max_rot_velocity = t.Number("rotor", "max_rot_velocity", "rad/s", 0.0, true);
  r.command_scale = t.Number("rotor", "command_scale", "rad/s", 0.0, true);
  r.command_offset = t.Number("rotor", "command_offset", "rad/s", -INFINITY, false);
  a.rotor_drag_coefficient =
      t.Number("rotor", "rotor_drag_coefficient", "N s^2/(m rad)", 0.0, false);
  r.axial_thrust_speed = t.Number("rotor", "axial_thrust_speed", "m/s", 0.0, true, true);
  const auto spin = t.Array<4>("rotor", "spin", "a list of +1 (CCW) or -1 (CW)");
  for (int i = 0; i < 4; ++i) {
    const std::optional<int64_t> s = spin[i]->value_exact<int64_t>();
    if (!s || (*s != 1 && *s != -1)) t.Fail("[rotor] spin", "values must be 1 or -1");
    a.spin[i] = static_cast<int>(*s);
  }
  const auto drag = t.Array<3>("body", "drag", "a list of N/(m/s)^2 along body x, y, z");
  for (int i = 0; i < 3; ++i) {
    a.body_drag[i] = t.NumberOf(*drag[i], "[body] drag", "N/(m/s)^2", 0.0, false);
  }

  if (const toml::node* sets = root.get("mass_sets")) {
    const toml::table* table = sets->as_table();
    if (!table) t.Fail("mass_sets", "must be a table of [mass_sets.NAME] tables");
    for (const auto& [key, node] : *table) {
      const std::string name(key.str());
      const std::string shown = "[mass_sets." + name + "]";
      const toml::table* set = node.as_table();
      if (!set) t.Fail(shown, "must be a table with mass and inertia");
      if (name == "file") t.Fail(shown, "'file' is the MJCF's own mass set");
      MassSetData data;
      for (const auto& [inner, value] : *set) {
        const std::string k(inner.str());
        if (k == "mass") {
          data.mass = t.NumberOf(value, shown + " mass", "kg", 0.0, true);
        } else if (k == "inertia") {
          const toml::array* arr = value.as_array();
          if (!arr || arr->size() != 3) t.Fail(shown + " inertia", "must be 3 numbers (kg m^2)");
          for (int i = 0; i < 3; ++i) {
            data.inertia[i] = t.NumberOf(*arr->get(i), shown + " inertia", "kg m^2", 0.0, true);
          }
        } else {
          t.Fail(shown + " " + k, "unknown key (mass and inertia)");
        }
      }
      if (!(data.mass > 0)) t.Fail(shown + " mass", "missing (kg)");
      if (!(data.inertia[0] > 0)) t.Fail(shown + " inertia", "missing (kg m^2)");
      a.mass_sets[name] = data;
    }
  }

  const toml::node* px4 = root.get("px4");
  if (!px4 || !px4->as_table()) {
    t.Fail("[px4]", "missing (the PX4 parameters the airframe sets; may be empty)");
  }
  control::CascadeParams cascade;
  ParamList params;
  cascade.Describe(params);
  for (const auto& [key, node] : *px4->as_table()) {
    const std::string name(key.str());
    const auto& all = params.params();
    const auto it =
        std::find_if(all.begin(), all.end(), [&](const Param& p) { return p.name == name; });
    if (it == all.end()) {
      t.Fail("[px4] " + name,
             "unknown: not a PX4 parameter of the cascade (docs/configuration.md, "
             "[cascade])");
    }
    a.px4.emplace_back(name, Px4Value(t, *it, node));
  }
  t.RefuseUnknown({"mass_sets", "px4"});
  return a;
}

}  // namespace airpilot
