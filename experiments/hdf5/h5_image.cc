#include "experiments/hdf5/h5_image.h"

#include <unistd.h>

#include <atomic>
#include <cstdint>

#include "experiments/hdf5/h5_detail.h"

namespace airpilot::h5 {

// The in-memory ("core") driver without a backing file: HDF5 reads and writes only memory.
Handle MemoryAccess(const std::string& path) {
  Handle props(Check(H5Pcreate(H5P_FILE_ACCESS), "cannot make file properties for " + path));
  CheckStatus(H5Pset_fapl_core(props.get(), size_t{4} << 20, /*backing_store=*/0),
              "cannot choose the in-memory driver for " + path);
  // The 1.8 file format: readable by every HDF5 and h5py in use, and its metadata is
  // checksummed (version-2 object headers, B-trees and heaps).
  CheckStatus(H5Pset_libver_bounds(props.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST),
              "cannot set the format of " + path);
  return props;
}

// The core driver refuses an image under the name of a file that exists on disk, and takes two
// opens of one name for the same file: each in-memory file gets a name of its own, never on disk
// (our messages name `path`, kept by File and Group).
std::string MemoryName(const std::string& path) {
  static std::atomic<uint64_t> count{0};
  return path + ".in-memory-" + std::to_string(::getpid()) + "-" + std::to_string(count++);
}

Handle OpenBytes(const std::string& path, std::string bytes, unsigned flags) {
  Handle props = MemoryAccess(path);
  CheckStatus(H5Pset_file_image(props.get(), bytes.data(), bytes.size()),
              "cannot load " + path + " into memory");
  bytes = std::string();  // HDF5 keeps its own copy
  const hid_t id = H5Fopen(MemoryName(path).c_str(), flags, props.get());
  if (id < 0) {
    const std::string detail = LastHdf5Message();
    throw CorruptFileError(path + " is not an HDF5 file (or was cut short)" +
                           (detail.empty() ? "" : ": " + detail));
  }
  return Handle(id);
}

}  // namespace airpilot::h5
