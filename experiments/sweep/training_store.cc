#include "experiments/sweep/training_store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "common/errors.h"
#include "experiments/config/toml_writer.h"
#include "experiments/run/checkpoint.h"
#include "experiments/run/training.h"
#include "experiments/sweep/stable_id.h"
#include "experiments/sweep/sweep.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::string TrainingKeyText(const std::string& config_toml) {
  std::istringstream in(config::WithoutTables(config_toml, {"run", "evaluation", "render"}));
  std::string line, out, table;
  while (std::getline(in, line)) {
    const std::string t = config::TableOfLine(line);
    if (!t.empty()) table = t;
    if (table == "train" &&
        (line.rfind("timesteps = ", 0) == 0 || line.rfind("checkpoint_interval = ", 0) == 0)) {
      continue;
    }
    out += line + "\n";
  }
  return out;
}

int64_t TrainingBudget(const std::string& config_toml) {
  std::istringstream in(config_toml);
  std::string line, table;
  while (std::getline(in, line)) {
    const std::string t = config::TableOfLine(line);
    if (!t.empty()) table = t;
    if (table == "train" && line.rfind("timesteps = ", 0) == 0) {
      try {
        return std::stoll(line.substr(12));
      } catch (const std::exception&) {
        return -1;
      }
    }
  }
  return -1;
}

std::string TrainingKeyId(const std::string& config_toml, const std::string& inputs_text) {
  StableHash h;
  h.Add(TrainingKeyText(config_toml));
  h.Add(inputs_text);
  return h.Hex();
}

TrainingStore::TrainingStore(const std::string& root, const std::string& config_toml,
                             const std::string& inputs_text)
    : key_text_(TrainingKeyText(config_toml)),
      dir_((fs::path(root) / TrainingKeyId(config_toml, inputs_text)).string()) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) {
    throw std::runtime_error(dir_ + ": cannot create the training store folder" +
                             (ec ? " (" + ec.message() + ")" : ""));
  }
}

TrainingStore::~TrainingStore() {
  if (lock_fd_ >= 0) close(lock_fd_);  // releases the flock
}

std::vector<std::pair<int64_t, std::string>> TrainingStore::Snapshots() const {
  std::vector<std::pair<int64_t, std::string>> found;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const fs::path p = e.path();
    if (p.extension() != ".ckpt") continue;  // the lock, temporary files, damaged/
    const std::string stem = p.stem().string();
    if (stem.empty() || stem.size() > 18 ||
        stem.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    found.emplace_back(std::stoll(stem), p.string());
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::string TrainingStore::SnapshotProblem(const std::string& path) const {
  try {
    // The header and the CRC-32 of every byte; the body is the trainer's to read.
    const std::string config = ReadCheckpointFile(
        path, [](std::istream&) {}, /*whole_file=*/false);
    if (TrainingKeyText(config) != key_text_) {
      return "it was written by another training (its config differs from this key's)";
    }
  } catch (const BadInputError& e) {
    const std::string what = e.what();
    // ReadCheckpointFile names the file first: keep only why.
    return what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what;
  }
  return "";
}

std::string TrainingStore::SetAside(const std::string& path) const {
  const fs::path folder = fs::path(dir_) / kDamagedFolder;
  fs::create_directories(folder);
  const std::string name = fs::path(path).filename().string();
  fs::path target = folder / name;
  for (int n = 1; fs::exists(target); ++n) target = folder / (name + "." + std::to_string(n));
  fs::rename(path, target);
  return target.string();
}

std::string TrainingStore::BestSnapshot(int64_t budget, const OnDamaged& on_damaged) const {
  const auto snapshots = Snapshots();
  for (auto it = snapshots.rbegin(); it != snapshots.rend(); ++it) {
    if (it->first > budget) continue;
    const std::string problem = SnapshotProblem(it->second);
    if (problem.empty()) return it->second;
    const std::string moved = SetAside(it->second);
    if (on_damaged) {
      on_damaged(
          fmt::format("training store snapshot {} cannot be used ({}): moved to {}; the "
                      "training goes on from the furthest good snapshot",
                      it->second, problem, moved));
    }
  }
  return "";
}

void TrainingStore::Lock() {
  if (lock_fd_ >= 0) return;
  const std::string path = (fs::path(dir_) / "lock").string();
  lock_fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    throw std::runtime_error(path + ": cannot open the training store's lock (" +
                             std::strerror(errno) + ")");
  }
  while (flock(lock_fd_, LOCK_EX) != 0) {
    if (errno != EINTR) {
      throw std::runtime_error(path + ": cannot lock (" + std::string(std::strerror(errno)) + ")");
    }
  }
}

}  // namespace airpilot
