#include "experiments/hdf5/h5_repair.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace airpilot::h5 {

// HDF5 1.10's H5Fget_file_image clears the superblock's status flags in the image without
// updating the superblock's checksum (version 2 and 3 superblocks), so the image would not open.
// The checksum is HDF5's own metadata checksum (Jenkins' lookup3), exported by the library.
extern "C" uint32_t H5_checksum_metadata(const void* data, size_t len, uint32_t initval);

void RepairSuperblockChecksum(std::string& image, const std::string& path) {
  if (image.size() < 12 || image.compare(0, 8, "\x89HDF\r\n\x1a\n") != 0) {
    throw std::runtime_error("the image of " + path + " does not start with an HDF5 superblock");
  }
  const int version = static_cast<unsigned char>(image[8]);
  if (version < 2) return;  // versions 0 and 1 carry no checksum
  const size_t offsets = static_cast<unsigned char>(image[9]);
  const size_t covered = 12 + 4 * offsets;  // signature .. root object header address
  if (image.size() < covered + 4) throw std::runtime_error("the image of " + path + " is short");
  const uint32_t sum = H5_checksum_metadata(image.data(), covered, 0);
  std::memcpy(image.data() + covered, &sum, 4);
}

}  // namespace airpilot::h5
