#include "experiments/run/checkpoint.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/binary_io.h"

namespace airpilot {

void WriteCheckpointFile(const std::string& path, const std::string& config_toml,
                         const std::function<void(std::ostream&)>& body) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write checkpoint (" + tmp + ")");
    BinaryWriter w(out);
    w.Bytes(kCheckpointMagic, sizeof(kCheckpointMagic));
    w.Scalar<int32_t>(kCheckpointVersion);
    w.Scalar<int64_t>(static_cast<int64_t>(config_toml.size()));
    w.Bytes(config_toml.data(), config_toml.size());
    body(out);
    w.Bytes("END!", 4);
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": writing the checkpoint failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the checkpoint into place: " + ec.message());
  }
}

std::string ReadCheckpointFile(const std::string& path,
                               const std::function<void(std::istream&)>& body, bool whole_file) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": no such checkpoint");
  try {
    BinaryReader r(in);
    char magic[sizeof(kCheckpointMagic)];
    r.Bytes(magic, sizeof(magic), "the header");
    if (std::string(magic, sizeof(magic) - 1) != kCheckpointMagic) {
      throw std::runtime_error("not an airpilot checkpoint");
    }
    const int version = r.Scalar<int32_t>("the version");
    if (version != kCheckpointVersion) {
      throw std::runtime_error("checkpoint version " + std::to_string(version) + ", expected " +
                               std::to_string(kCheckpointVersion) +
                               ": written by another airpilot build, it cannot be read");
    }
    const int64_t n = r.Scalar<int64_t>("the config size");
    if (n < 0 || n > (int64_t{1} << 26)) throw std::runtime_error("corrupt config size");
    std::string config(static_cast<size_t>(n), '\0');
    r.Bytes(config.data(), config.size(), "the config");
    body(in);
    if (!whole_file) return config;
    char end[4];
    r.Bytes(end, 4, "the end marker");
    if (std::string(end, 4) != "END!") throw std::runtime_error("corrupt end marker");
    return config;
  } catch (const std::runtime_error& e) {
    // A checkpoint that cannot be used is bad input to the command (exit code 2).
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace airpilot
