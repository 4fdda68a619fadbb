#include "experiments/run/checkpoint.h"

#include <zlib.h>

#include <cstring>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/binary_io.h"
#include "common/errors.h"

namespace airpilot {
namespace {

uint32_t Crc32(std::string_view bytes) {
  // Checkpoints are megabytes at most: one zlib call (its length is 32 bits).
  return static_cast<uint32_t>(crc32(crc32(0L, Z_NULL, 0),
                                     reinterpret_cast<const Bytef*>(bytes.data()),
                                     static_cast<uInt>(bytes.size())));
}

}  // namespace

void WriteCheckpointFile(const std::string& path, const std::string& config_toml,
                         const std::function<void(std::ostream&)>& body) {
  std::ostringstream out(std::ios::binary);
  BinaryWriter w(out);
  w.Bytes(kCheckpointMagic, sizeof(kCheckpointMagic));
  w.Scalar<int32_t>(kCheckpointVersion);
  w.Scalar<int64_t>(static_cast<int64_t>(config_toml.size()));
  w.Bytes(config_toml.data(), config_toml.size());
  body(out);
  w.Bytes("END!", 4);
  std::string bytes = std::move(out).str();
  const uint32_t crc = Crc32(bytes);
  bytes.append(reinterpret_cast<const char*>(&crc), sizeof(crc));
  WriteFileAtomically(path, bytes);
}

std::string ReadCheckpointFile(const std::string& path,
                               const std::function<void(std::istream&)>& body, bool whole_file) {
  std::string bytes;
  try {
    bytes = ReadFileBytes(path);
  } catch (const std::runtime_error& e) {
    throw BadInputError("cannot read the checkpoint: " + std::string(e.what()));
  }
  if (bytes.empty()) throw BadInputError(path + " is empty (0 bytes), not an airpilot checkpoint");
  try {
    std::istringstream in(bytes, std::ios::binary);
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
    // Every byte before the CRC-32 at the end must match it: a damaged checkpoint is refused
    // whole, before any of it is used.
    uint32_t stored = 0;
    if (bytes.size() < sizeof(stored) + 4) throw std::runtime_error("cut short");
    std::memcpy(&stored, bytes.data() + bytes.size() - sizeof(stored), sizeof(stored));
    if (stored != Crc32(std::string_view(bytes).substr(0, bytes.size() - sizeof(stored)))) {
      throw std::runtime_error(
          "corrupt: its CRC-32 does not match its bytes (damaged or cut short)");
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
    if (static_cast<size_t>(in.tellg()) != bytes.size() - sizeof(stored)) {
      throw std::runtime_error("corrupt: bytes follow the end marker");
    }
    return config;
  } catch (const std::runtime_error& e) {
    // A checkpoint that cannot be used is bad input to the command (exit code 2).
    throw BadInputError(path + ": " + e.what());
  }
}

}  // namespace airpilot
