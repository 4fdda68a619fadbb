#include "experiments/config/toml_parse.h"

#include <fmt/format.h>

#include <memory>
#include <vector>

namespace airpilot::config {
namespace {

// A lexical pass over TOML text that tracks only what nests: table headers, dotted keys, inline
// tables and arrays (strings and comments are skipped so that their brackets and dots do not
// count). It does not validate: whatever it misreads in bad TOML, toml++ reports next.
class DepthScan {
 public:
  DepthScan(std::string_view text, std::string_view source_name)
      : text_(text), path_(std::make_shared<const std::string>(source_name)) {}

  void Run() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '#') {
        SkipComment();
      } else if (c == '\n') {
        Advance();
        if (stack_.empty()) {  // a top-level statement ends with its line
          top_key_ = true;
          after_header_ = false;
          parts_ = 0;
        }
      } else if (c == ' ' || c == '\t' || c == '\r') {
        Advance();
      } else if (after_header_) {
        if (c == '"' || c == '\'') {
          SkipString(/*multiline=*/false);
        } else {
          Advance();
        }
      } else if (InKey()) {
        KeyChar(c);
      } else {
        ValueChar(c);
      }
    }
  }

 private:
  struct Frame {
    char kind;            // '[' (array) or '{' (inline table)
    int depth;            // its own depth
    bool key_expected;    // '{' only: a key comes next (at the start and after a ',')
    int value_depth = 0;  // '{' only: the depth of the current key's value
  };

  bool InKey() const {
    return stack_.empty() ? top_key_ : stack_.back().kind == '{' && stack_.back().key_expected;
  }

  // The depth a key part or a container opened at the current place gets, minus one.
  int KeyBase() const { return stack_.empty() ? header_ : stack_.back().depth; }
  int ValueBase() const {
    if (stack_.empty()) return top_value_depth_;
    return stack_.back().kind == '[' ? stack_.back().depth : stack_.back().value_depth;
  }

  void KeyChar(char c) {
    if (stack_.empty() && parts_ == 0 && c == '[') {
      ReadHeader();
      return;
    }
    if (c == '=') {
      Advance();
      const int depth = KeyBase() + parts_;
      parts_ = 0;
      if (stack_.empty()) {
        top_key_ = false;
        top_value_depth_ = depth;
      } else {
        stack_.back().key_expected = false;
        stack_.back().value_depth = depth;
      }
      return;
    }
    if (c == '}' && !stack_.empty()) {  // an empty inline table, or a trailing comma
      Advance();
      Pop();
      return;
    }
    if (c == '.') {
      ++parts_;
      Check(KeyBase() + parts_);
      Advance();
      return;
    }
    if (parts_ == 0) {
      parts_ = 1;
      Check(KeyBase() + parts_);
    }
    if (c == '"' || c == '\'') {
      SkipString(/*multiline=*/false);
    } else {
      Advance();
    }
  }

  void ValueChar(char c) {
    if (c == '"' || c == '\'') {
      SkipString(/*multiline=*/true);
    } else if (c == '[' || c == '{') {
      const int depth = ValueBase() + 1;
      Check(depth);
      stack_.push_back({c, depth, c == '{'});
      parts_ = 0;
      Advance();
    } else if (c == ']' || c == '}') {
      Advance();
      if (!stack_.empty()) Pop();
    } else if (c == ',' && !stack_.empty() && stack_.back().kind == '{') {
      stack_.back().key_expected = true;
      parts_ = 0;
      Advance();
    } else {
      Advance();
    }
  }

  void Pop() {
    stack_.pop_back();
    parts_ = 0;
  }

  // [a.b.c] or [[a.b.c]]: the parts (one more for an array of tables) are the depth of the keys
  // below it.
  void ReadHeader() {
    Advance();
    int extra = 0;
    if (Peek() == '[') {
      extra = 1;
      Advance();
    }
    int parts = 0;
    while (pos_ < text_.size() && Peek() != '\n' && Peek() != ']' && Peek() != '#') {
      const char c = Peek();
      if (c == ' ' || c == '\t') {
        Advance();
        continue;
      }
      if (c == '.' || parts == 0) {
        ++parts;
        Check(parts + extra);
      }
      if (c == '"' || c == '\'') {
        SkipString(/*multiline=*/false);
      } else {
        Advance();
      }
    }
    header_ = parts + extra;
    after_header_ = true;  // the rest of the line holds "]" or "]]", a comment, or errors
  }

  void SkipComment() {
    while (pos_ < text_.size() && Peek() != '\n') Advance();
  }

  // At a quote: to just past the string. A single-line string also ends at the end of the line
  // (an unterminated one, which toml++ reports).
  void SkipString(bool multiline) {
    const char quote = Peek();
    const bool basic = quote == '"';
    if (multiline && Peek(1) == quote && Peek(2) == quote) {
      Advance();
      Advance();
      Advance();
      while (pos_ < text_.size()) {
        if (basic && Peek() == '\\') {
          Advance();
          if (pos_ < text_.size()) Advance();
          continue;
        }
        if (Peek() == quote && Peek(1) == quote && Peek(2) == quote) {
          Advance();
          Advance();
          Advance();
          // Up to two more quotes belong to the string (""""a"""" is "a" with quotes).
          for (int i = 0; i < 2 && Peek() == quote; ++i) Advance();
          return;
        }
        Advance();
      }
      return;
    }
    Advance();
    while (pos_ < text_.size() && Peek() != '\n') {
      if (basic && Peek() == '\\') {
        Advance();
        if (pos_ < text_.size() && Peek() != '\n') Advance();
        continue;
      }
      if (Peek() == quote) {
        Advance();
        return;
      }
      Advance();
    }
  }

  char Peek(size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }

  void Advance() {
    const char c = text_[pos_++];
    if (c == '\n') {
      ++line_;
      column_ = 1;
    } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {  // one column per UTF-8 character
      ++column_;
    }
  }

  void Check(int depth) const {
    if (depth <= kMaxTomlDepth) return;
    static const std::string message = fmt::format(
        "nested deeper than {} levels (the parts of table headers and dotted keys, inline "
        "tables and arrays, counted together); no config nests so deep",
        kMaxTomlDepth);
    throw toml::parse_error(message.c_str(), toml::source_position{line_, column_}, path_);
  }

  std::string_view text_;
  toml::source_path_ptr path_;
  size_t pos_ = 0;
  toml::source_index line_ = 1;
  toml::source_index column_ = 1;
  std::vector<Frame> stack_;
  int header_ = 0;             // the depth of the current [table]
  bool top_key_ = true;        // at the top level, a key (or a header) may start here
  bool after_header_ = false;  // the rest of a header's line
  int top_value_depth_ = 0;    // the depth of the top-level key whose value is being read
  int parts_ = 0;              // the parts of the key being read
};

}  // namespace

toml::table ParseToml(std::string_view text, std::string_view source_name) {
  DepthScan(text, source_name).Run();
  return toml::parse(text, source_name);
}

}  // namespace airpilot::config
