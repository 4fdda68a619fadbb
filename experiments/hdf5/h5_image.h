// A file's bytes <-> HDF5's in-memory ("core") driver: the file access properties and the
// private names under which HDF5 holds a file in memory only, never writing to disk itself.
#pragma once

#include <string>

#include "experiments/hdf5/h5.h"

namespace airpilot::h5 {

// The in-memory ("core") driver without a backing file: HDF5 reads and writes only memory.
Handle MemoryAccess(const std::string& path);

// A name of its own for each in-memory file of `path`, never on disk.
std::string MemoryName(const std::string& path);

// `bytes` opened as an in-memory HDF5 file with `flags`; CorruptFileError naming `path` when
// they are not an HDF5 file (or one cut short).
Handle OpenBytes(const std::string& path, std::string bytes, unsigned flags);

}  // namespace airpilot::h5
