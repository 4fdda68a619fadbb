// JsonWriter: key/value calls -> one compact JSON object as text, for --json outputs. Doubles are
// printed shortest-round-trip; non-finite numbers become null (JSON has no inf or NaN).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

namespace airpilot {

class JsonWriter {
 public:
  JsonWriter& BeginObject(const char* key = nullptr) { return Open(key, '{'); }
  JsonWriter& EndObject() { return Close('}'); }
  JsonWriter& BeginArray(const char* key = nullptr) { return Open(key, '['); }
  JsonWriter& EndArray() { return Close(']'); }

  JsonWriter& Value(const char* key, double v) {
    Key(key);
    out_ += std::isfinite(v) ? fmt::format("{}", v) : "null";
    return *this;
  }
  JsonWriter& Value(const char* key, int v) { return Raw(key, std::to_string(v)); }
  JsonWriter& Value(const char* key, long v) { return Raw(key, std::to_string(v)); }
  JsonWriter& Value(const char* key, bool v) { return Raw(key, v ? "true" : "false"); }
  JsonWriter& Value(const char* key, const std::string& v) { return Raw(key, Quote(v)); }
  JsonWriter& Value(const char* key, const char* v) { return Raw(key, Quote(v)); }
  template <class Vec>
  JsonWriter& Vector3(const char* key, const Vec& v) {
    BeginArray(key);
    for (int i = 0; i < 3; ++i) Value(nullptr, static_cast<double>(v[i]));
    return EndArray();
  }

  const std::string& str() const { return out_; }

  static std::string Quote(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      switch (c) {
        case '"':
          q += "\\\"";
          break;
        case '\\':
          q += "\\\\";
          break;
        case '\n':
          q += "\\n";
          break;
        case '\t':
          q += "\\t";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20)
            q += fmt::format("\\u{:04x}", c);
          else
            q += c;
      }
    }
    return q + "\"";
  }

 private:
  void Key(const char* key) {
    if (!first_.empty() && !first_.back()) out_ += ',';
    if (!first_.empty()) first_.back() = false;
    if (key) out_ += Quote(key) + ":";
  }
  JsonWriter& Raw(const char* key, const std::string& text) {
    Key(key);
    out_ += text;
    return *this;
  }
  JsonWriter& Open(const char* key, char bracket) {
    Key(key);
    out_ += bracket;
    first_.push_back(true);
    return *this;
  }
  JsonWriter& Close(char bracket) {
    out_ += bracket;
    first_.pop_back();
    return *this;
  }
  std::string out_;
  std::vector<bool> first_;
};

}  // namespace airpilot
