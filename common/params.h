// Parameter schema: a params struct lists its fields (name, unit, range, doc) into a ParamList
// of typed pointers; config loading, validation, printing and docs all walk that one list.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace airpilot {

using Vec3Param = std::array<double, 3>;

enum class ParamKind { kDouble, kInt, kBool, kString, kChoice, kVec3 };

struct Param {
  std::string name;  // key inside its section, e.g. "MPC_XY_P"
  ParamKind kind;
  void* ptr;         // points into the struct that described itself
  std::string unit;  // "m/s", "1/s", "" for dimensionless
  std::string doc;
  double lo = -1e300;  // inclusive range; for kVec3 it applies to every component
  double hi = 1e300;
  std::vector<std::string> choices;  // kChoice only
  // A path (kString): receives the folder its relative value resolves against, that of the config
  // file that set it ("" when none did); null for other keys.
  std::string* folder = nullptr;
  // A kString left out of the resolved TOML while empty (a key added after configs were
  // written, whose empty value means "as before": their text, and so their run ids, stay).
  bool omit_when_empty = false;
};

// Collects the fields of one section. Fields are added in the order they are printed.
class ParamList {
 public:
  void Add(const std::string& name, double& v, const std::string& unit, double lo, double hi,
           const std::string& doc) {
    params_.push_back({name, ParamKind::kDouble, &v, unit, doc, lo, hi, {}});
  }
  void Add(const std::string& name, int& v, const std::string& unit, double lo, double hi,
           const std::string& doc) {
    params_.push_back({name, ParamKind::kInt, &v, unit, doc, lo, hi, {}});
  }
  void Add(const std::string& name, bool& v, const std::string& doc) {
    params_.push_back({name, ParamKind::kBool, &v, "", doc, 0, 1, {}});
  }
  void Add(const std::string& name, std::string& v, const std::string& doc) {
    params_.push_back({name, ParamKind::kString, &v, "", doc, 0, 0, {}});
  }
  // A file path: `folder` receives the folder of the config file that set it (see Param::folder).
  void AddPath(const std::string& name, std::string& v, std::string& folder,
               const std::string& doc) {
    params_.push_back({name, ParamKind::kString, &v, "", doc, 0, 0, {}, &folder});
  }
  // A string key written to the resolved TOML only when not empty (Param::omit_when_empty).
  void AddOptional(const std::string& name, std::string& v, const std::string& doc) {
    params_.push_back({name, ParamKind::kString, &v, "", doc, 0, 0, {}, nullptr, true});
  }
  void AddChoice(const std::string& name, std::string& v, std::vector<std::string> choices,
                 const std::string& doc) {
    params_.push_back({name, ParamKind::kChoice, &v, "", doc, 0, 0, std::move(choices)});
  }
  void Add(const std::string& name, Vec3Param& v, const std::string& unit, double lo, double hi,
           const std::string& doc) {
    params_.push_back({name, ParamKind::kVec3, &v, unit, doc, lo, hi, {}});
  }
  const std::vector<Param>& params() const { return params_; }

 private:
  std::vector<Param> params_;
};

// A failed cross-field check: the key it concerns, why, and the other keys the check compared it
// with (names in the key's section, or "section.key"): the config loader blames whichever input
// set one of them last, so an error that one override causes names that override.
struct ParamError {
  std::string key;
  std::string message;
  std::vector<std::string> related = {};
};

// In `related`: the check compared its key with the physics rate, which is no key but the
// model's timestep (the config loader names the model file and model.path for it).
inline constexpr char kPhysicsRateRelated[] = "physics_rate_hz";

// Every field of a ParamList against its own range (finite, lo <= v <= hi, for doubles, ints and
// each vec3 component) and choice list: the one copy of the per-field checks that the config
// loader and each struct's Validate() share.
std::vector<ParamError> RangeErrors(const ParamList& list);

// The same for a params struct: Describe() takes non-const references (loaders write through
// them), so a copy is described.
template <class Params>
std::vector<ParamError> RangeErrorsOf(const Params& params) {
  Params copy = params;
  ParamList list;
  copy.Describe(list);
  return RangeErrors(list);
}

}  // namespace airpilot
