#include "experiments/hdf5/h5_seal.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "common/atomic_file.h"

namespace airpilot::h5 {
namespace {

// The seal: 32 bytes after the end of the HDF5 data, which every HDF5 reader ignores: a magic,
// the sealed size and a CRC-32 (zlib) of everything before the seal. HDF5 truncates a file to
// its data when another program (h5py, say) changes it, so a changed file has no seal rather
// than a wrong one: only damage breaks a seal.
constexpr char kSealMagic[] = "airpilot-crc32\n";  // 15 characters + NUL: 16 bytes
constexpr size_t kSealSize = 32;                   // magic, u64 size, u32 crc, 4 zero bytes

uint32_t Crc32(std::string_view bytes) {
  const auto* data = reinterpret_cast<const Bytef*>(bytes.data());
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib's length is 32 bits: feed it in slices.
  for (size_t at = 0; at < bytes.size();) {
    const size_t n = std::min<size_t>(bytes.size() - at, size_t{1} << 30);
    crc = crc32(crc, data + at, static_cast<uInt>(n));
    at += n;
  }
  return static_cast<uint32_t>(crc);
}

bool HasSealMagic(std::string_view bytes) {
  return bytes.size() >= kSealSize &&
         std::memcmp(bytes.data() + bytes.size() - kSealSize, kSealMagic, 16) == 0;
}

}  // namespace

SealState SealOf(std::string_view bytes) {
  if (!HasSealMagic(bytes)) return SealState::kNone;
  const char* seal = bytes.data() + bytes.size() - kSealSize;
  uint64_t size = 0;
  uint32_t crc = 0;
  std::memcpy(&size, seal + 16, 8);
  std::memcpy(&crc, seal + 24, 4);
  const bool ok = size == bytes.size() - kSealSize && crc == Crc32(bytes.substr(0, size)) &&
                  std::all_of(seal + 28, seal + 32, [](char c) { return c == 0; });
  return ok ? SealState::kMatches : SealState::kBroken;
}

void AppendSeal(std::string& bytes) {
  const uint64_t size = bytes.size();
  const uint32_t crc = Crc32(bytes);
  char seal[kSealSize] = {0};
  std::memcpy(seal, kSealMagic, 16);
  std::memcpy(seal + 16, &size, 8);
  std::memcpy(seal + 24, &crc, 4);
  bytes.append(seal, kSealSize);
}

SealState CheckSeal(const std::string& path) { return SealOf(ReadFileBytes(path)); }

}  // namespace airpilot::h5
