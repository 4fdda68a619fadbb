// The image H5Fget_file_image returns -> its superblock checksum recomputed -> an image that
// opens (HDF5 1.10 clears the superblock's status flags without updating the checksum).
#pragma once

#include <string>

namespace airpilot::h5 {

// Rewrites the checksum of a version 2 or 3 superblock at the start of `image` (versions 0 and 1
// carry none); std::runtime_error naming `path` for an image that does not start with one.
void RepairSuperblockChecksum(std::string& image, const std::string& path);

}  // namespace airpilot::h5
