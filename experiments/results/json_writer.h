// JsonWriter: key/value calls -> one compact JSON object as text, for --json outputs. nlohmann-json
// builds the tree and writes it (escaping, shortest round-trip doubles); keys keep their insertion
// order. Non-finite doubles become null: JSON has no inf or NaN, and readers (Python's json, jq)
// reject the bare tokens.
#pragma once

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace airpilot {

class JsonWriter {
 public:
  JsonWriter& BeginObject(const char* key = nullptr) { return Open(key, Json::object()); }
  JsonWriter& EndObject() { return Close(); }
  JsonWriter& BeginArray(const char* key = nullptr) { return Open(key, Json::array()); }
  JsonWriter& EndArray() { return Close(); }

  // Whole numbers print as integers ("1", not "1.0"), as they did before nlohmann-json, so that
  // text matched by scripts stays the same; the JSON value is the same either way.
  JsonWriter& Value(const char* key, double v) {
    if (!std::isfinite(v)) return Put(key, nullptr);
    if (v == std::trunc(v) && std::fabs(v) < kMaxExactInteger) {
      return Put(key, static_cast<int64_t>(v));
    }
    return Put(key, v);
  }
  JsonWriter& Value(const char* key, int v) { return Put(key, v); }
  JsonWriter& Value(const char* key, long v) { return Put(key, v); }
  JsonWriter& Value(const char* key, bool v) { return Put(key, v); }
  JsonWriter& Value(const char* key, const std::string& v) { return Put(key, v); }
  JsonWriter& Value(const char* key, const char* v) { return Put(key, v); }
  template <class Vec>
  JsonWriter& Vector3(const char* key, const Vec& v) {
    BeginArray(key);
    for (int i = 0; i < 3; ++i) Value(nullptr, static_cast<double>(v[i]));
    return EndArray();
  }

  // Invalid UTF-8 (a file name, say) is replaced by U+FFFD rather than thrown on.
  std::string str() const { return root_.dump(-1, ' ', false, Json::error_handler_t::replace); }

 private:
  using Json = nlohmann::ordered_json;
  static constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53

  // Adds v under key to the innermost open object, or to the end of the innermost open array
  // (key is then ignored); the first value becomes the root. Returns where v now lives.
  Json& Add(const char* key, Json v) {
    if (open_.empty()) return root_ = std::move(v);
    Json& parent = *open_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return parent.back();
    }
    return parent[key] = std::move(v);
  }
  JsonWriter& Put(const char* key, Json v) {
    Add(key, std::move(v));
    return *this;
  }
  // Only the innermost container grows, so the pointers to those enclosing it stay valid.
  JsonWriter& Open(const char* key, Json container) {
    open_.push_back(&Add(key, std::move(container)));
    return *this;
  }
  JsonWriter& Close() {
    open_.pop_back();
    return *this;
  }

  Json root_;
  std::vector<Json*> open_;
};

}  // namespace airpilot
