#include "experiments/sweep/training_store.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "experiments/config/toml_writer.h"
#include "experiments/run/training.h"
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

TrainingStore::TrainingStore(const std::string& root, const std::string& config_toml)
    : dir_((fs::path(root) / StableId(TrainingKeyText(config_toml))).string()) {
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

std::string TrainingStore::BestSnapshot(int64_t budget) const {
  int64_t best = -1;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const fs::path p = e.path();
    if (p.extension() != ".ckpt") continue;  // the lock, temporary files
    const std::string stem = p.stem().string();
    if (stem.empty() || stem.find_first_not_of("0123456789") != std::string::npos) continue;
    const int64_t steps = std::stoll(stem);
    if (steps <= budget && steps > best) best = steps;
  }
  return best < 0 ? "" : SnapshotFile(dir_, best);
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
