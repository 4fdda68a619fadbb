#include "experiments/sweep/run_inputs.h"

#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "envs/quadrotor_model.h"
#include "experiments/config/airframe_loader.h"
#include "experiments/config/config_error.h"
#include "experiments/config/env_setup.h"
#include "experiments/sweep/stable_id.h"
#include "experiments/sweep/sweep.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

struct Element {
  std::string tag;
  std::map<std::string, std::string> attributes;
};

// The elements of an MJCF text in document order, comments skipped: enough of XML to find the
// files a model names (MuJoCo's own parser has checked the file by the time this reads it).
std::vector<Element> ElementsOf(const std::string& xml) {
  static const std::regex comment("<!--[\\s\\S]*?-->");
  static const std::regex tag("<\\s*([A-Za-z_][\\w.:-]*)([^>]*)>");
  static const std::regex attribute("([A-Za-z_][\\w.:-]*)\\s*=\\s*(?:\"([^\"]*)\"|'([^']*)')");
  const std::string text = std::regex_replace(xml, comment, " ");
  std::vector<Element> out;
  for (auto t = std::sregex_iterator(text.begin(), text.end(), tag); t != std::sregex_iterator();
       ++t) {
    Element e{(*t)[1].str(), {}};
    const std::string attrs = (*t)[2].str();
    for (auto a = std::sregex_iterator(attrs.begin(), attrs.end(), attribute);
         a != std::sregex_iterator(); ++a) {
      e.attributes[(*a)[1].str()] = (*a)[2].matched ? (*a)[2].str() : (*a)[3].str();
    }
    out.push_back(std::move(e));
  }
  return out;
}

class InputReader {
 public:
  explicit InputReader(const ModelParams& model)
      : airframe_(LoadAirframe(FindAirframeFolder(model))),
        airframe_name_(AirframeName(model)),
        main_(ResolveScenePath(model, airframe_)),
        main_name_(model.path.empty() ? (fs::path(airframe_name_) / airframe_.scene).string()
                                      : model.path),
        main_dir_(fs::path(main_).parent_path()),
        name_dir_(fs::path(main_name_).parent_path()) {
    for (const std::string& f : AirframeVfsFiles(airframe_, main_)) vfs_.insert(f);
  }

  RunInputs Read() {
    Add(main_name_, main_, "");
    // The airframe's constants and PX4 parameters (its airframe.toml) shape the run too.
    Add((fs::path(airframe_name_) / "airframe.toml").string(), airframe_.toml_path, "");
    return std::move(inputs_);
  }

 private:
  // MuJoCo 2.2 resolves every relative file of a model (an include's too, at any depth) against
  // the main file's folder, and assets against meshdir / texturedir inside it.
  void Add(const std::string& name, const std::string& path, const std::string& from) {
    if (!seen_.insert(fs::path(path).lexically_normal().string()).second) return;
    std::string bytes;
    try {
      bytes = ReadFileBytes(path);
    } catch (const std::runtime_error& e) {
      throw config::ConfigError("model.path", "cannot read " + path +
                                                  (from.empty() ? "" : " (named by " + from + ")") +
                                                  ", a file of the model: " + e.what());
    }
    inputs_.files.push_back({name, path, StableId(bytes)});
    for (const Element& e : ElementsOf(bytes)) {
      if (e.tag == "compiler") {
        if (auto it = e.attributes.find("assetdir"); it != e.attributes.end()) {
          meshdir_ = texturedir_ = it->second;
        }
        if (auto it = e.attributes.find("meshdir"); it != e.attributes.end()) meshdir_ = it->second;
        if (auto it = e.attributes.find("texturedir"); it != e.attributes.end()) {
          texturedir_ = it->second;
        }
        continue;
      }
      const bool include = e.tag == "include";
      const bool mesh_like = e.tag == "mesh" || e.tag == "hfield" || e.tag == "skin";
      if (!include && !mesh_like && e.tag != "texture") continue;
      for (const auto& [key, file] : e.attributes) {
        if (file.empty() || key.rfind("file", 0) != 0) continue;  // file, fileright, ...
        // MuJoCo's VFS (models/airframes/README.md) answers first, by the name without folders:
        // "airframe.xml" is the airframe's MJCF, and the airframe's other files are its own.
        const std::string plain = fs::path(file).filename().string();
        if (plain == kAirframeInclude || vfs_.count(plain)) {
          const std::string in_folder = plain == kAirframeInclude ? airframe_.mjcf : plain;
          Add((fs::path(airframe_name_) / in_folder).lexically_normal().string(),
              (fs::path(airframe_.folder) / in_folder).string(), path);
          continue;
        }
        const std::string dir = include ? "" : mesh_like ? meshdir_ : texturedir_;
        const fs::path relative = fs::path(dir) / file;
        const fs::path at = relative.is_absolute() ? relative : main_dir_ / relative;
        const std::string shown =
            relative.is_absolute() ? relative.string() : (name_dir_ / relative).string();
        Add(fs::path(shown).lexically_normal().string(), at.lexically_normal().string(), path);
      }
    }
  }

  Airframe airframe_;
  std::string airframe_name_;
  std::string main_;
  std::string main_name_;
  fs::path main_dir_, name_dir_;
  std::set<std::string> vfs_;
  std::string meshdir_, texturedir_;
  std::set<std::string> seen_;
  RunInputs inputs_;
};

}  // namespace

std::string RunInputs::Text() const {
  std::string text;
  for (const RunInput& f : files) text += f.hash + " " + f.name + "\n";
  return text;
}

RunInputs ReadRunInputs(const ModelParams& model) { return InputReader(model).Read(); }

RunInputs ReadRunInputs(const std::string& model_path, const std::string& config_folder) {
  ModelParams model;
  model.path = model_path;
  model.folder = config_folder;
  return ReadRunInputs(model);
}

const RunInputs& RunInputsCache::Of(const ModelParams& model) {
  const std::vector<std::string> key{model.path, model.folder, model.airframe, model.airframe_dir,
                                     model.airframe_folder};
  auto it = inputs_.find(key);
  if (it == inputs_.end()) it = inputs_.emplace(key, ReadRunInputs(model)).first;
  return it->second;
}

std::string RunId(const std::string& config_toml, const RunInputs& inputs) {
  StableHash h;
  h.Add(config_toml);
  h.Add(inputs.Text());
  return h.Hex();
}

std::string ChangedInput(const std::string& stored, const RunInputs& now, const std::string& what) {
  for (const auto& [name, hash] : ParseInputsText(stored)) {
    for (const RunInput& f : now.files) {
      if (f.name != name || f.hash == hash) continue;
      return f.path + " changed since " + what + " was made with it (its hash was " + hash +
             ", now " + f.hash + "; " + name + " as the config names it)";
    }
  }
  return "";
}

void CheckTrainingInputs(const std::string& dir, bool resume, const RunInputs& inputs) {
  const fs::path record = fs::path(dir) / "inputs.txt";
  const fs::path checkpoint = fs::path(dir) / "checkpoint.ckpt";
  if (resume && fs::exists(record) && fs::exists(checkpoint)) {
    const std::string changed =
        ChangedInput(ReadFileBytes(record.string()), inputs, checkpoint.string());
    if (!changed.empty()) {
      throw BadInputError(changed +
                          ": resuming would continue a training of another model; put "
                          "the file back as it was, or train into another folder");
    }
  }
  if (!resume && fs::exists(checkpoint)) return;  // refused by the training: the record stays
  fs::create_directories(dir);
  WriteFileAtomically(record.string(), inputs.Text());
}

std::vector<std::pair<std::string, std::string>> ParseInputsText(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const size_t space = line.find(' ');
    if (space == std::string::npos) continue;
    out.emplace_back(line.substr(space + 1), line.substr(0, space));
  }
  return out;
}

}  // namespace airpilot
