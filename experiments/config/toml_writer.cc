#include "experiments/config/toml_writer.h"

#include <sstream>

#include "experiments/config/param_format.h"

namespace airpilot::config {
namespace {

// "# doc (unit: m/s; range: [0, 10])", with multi-line docs kept inside the comment.
std::string Comment(const Param& p) {
  std::string doc = p.doc;
  for (size_t pos = doc.find('\n'); pos != std::string::npos; pos = doc.find('\n', pos + 3)) {
    doc.replace(pos, 1, "\n# ");
  }
  std::vector<std::string> facts;
  if (!p.unit.empty()) facts.push_back("unit: " + p.unit);
  const std::string range = FormatRange(p);
  if (!range.empty()) facts.push_back(p.kind == ParamKind::kChoice ? range : "range: " + range);
  std::string text = "# " + doc;
  if (!facts.empty()) {
    if (!doc.empty()) text += ' ';
    text += '(';
    for (size_t i = 0; i < facts.size(); ++i) text += (i ? "; " : "") + facts[i];
    text += ')';
  }
  return text;
}

// "agent.ppo" -> "[agent.ppo]", quoting any part that is not a bare key.
std::string Header(const std::string& name) {
  std::string text = "[";
  size_t begin = 0;
  while (true) {
    const size_t dot = name.find('.', begin);
    text += FormatTomlKey(name.substr(begin, dot - begin));
    if (dot == std::string::npos) break;
    text += '.';
    begin = dot + 1;
  }
  return text + "]";
}

}  // namespace

std::string ToToml(const std::vector<Section>& sections) { return TomlWriter().Write(sections); }

std::string TomlWriter::Write(const std::vector<Section>& sections) {
  size_t n = 0;
  bool same = true;
  for (const Section& section : sections) {
    same = same && n < names_.size() && names_[n] == section.name;
    ++n;
    for (const Param& p : section.params.params()) {
      same = same && n < names_.size() && names_[n] == p.name;
      ++n;
    }
  }
  if (!same || n != names_.size()) {
    names_.clear();
    texts_.clear();
    for (const Section& section : sections) {
      names_.push_back(section.name);
      texts_.push_back("\n" + Header(section.name) + "\n");
      for (const Param& p : section.params.params()) {
        names_.push_back(p.name);
        texts_.push_back(Comment(p) + "\n" + FormatTomlKey(p.name) + " = ");
      }
    }
  }
  std::string out =
      "# Resolved configuration: every parameter with its current value.\n"
      "# Each comment gives what the key does, its unit and its valid range.\n";
  size_t i = 0;
  for (const Section& section : sections) {
    if (section.written && !section.written()) {
      i += 1 + section.params.params().size();
      continue;
    }
    out += texts_[i++];
    for (const Param& p : section.params.params()) {
      if (p.omit_when_empty && static_cast<const std::string*>(p.ptr)->empty()) {
        ++i;
        continue;
      }
      out += texts_[i++];
      out += FormatTomlValue(p);
      out += '\n';
    }
  }
  return out;
}

std::string FormatTomlNode(const toml::node& node) {
  if (const auto* s = node.as_string()) return QuoteTomlString(s->get());
  if (const auto* d = node.as_floating_point()) return FormatTomlDouble(d->get());
  if (const auto* a = node.as_array()) {
    std::string text = "[";
    for (size_t i = 0; i < a->size(); ++i) text += (i ? ", " : "") + FormatTomlNode(*a->get(i));
    return text + "]";
  }
  if (const auto* t = node.as_table()) {
    std::string text = "{";
    for (const auto& [key, value] : *t) {
      text +=
          (text.size() > 1 ? ", " : "") + FormatTomlKey(key.str()) + " = " + FormatTomlNode(value);
    }
    return text + "}";
  }
  // Integers, booleans, dates and times: toml++ writes them as TOML.
  std::ostringstream out;
  node.visit([&](const auto& v) { out << v; });
  return out.str();
}

std::string TableOfLine(const std::string& line) {
  if (line.size() < 3 || line.front() != '[' || line.back() != ']' || line[1] == '[') return "";
  return line.substr(1, line.size() - 2);
}

std::string WithoutTables(const std::string& toml, const std::vector<std::string>& tables) {
  const auto dropped = [&tables](const std::string& table) {
    for (const std::string& t : tables) {
      if (table == t || table.rfind(t + ".", 0) == 0) return true;
    }
    return false;
  };
  std::istringstream in(toml);
  std::string line, out;
  bool dropping = false;
  while (std::getline(in, line)) {
    const std::string table = TableOfLine(line);
    if (!table.empty()) dropping = dropped(table);
    if (!dropping) out += line + "\n";
  }
  return out;
}

}  // namespace airpilot::config
