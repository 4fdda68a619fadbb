# A thin RAII layer over the HDF5 C library; files reach the disk through common/atomic_file.h.
find_package(ZLIB REQUIRED)
airpilot_library(airpilot_hdf5
  SOURCES h5.cc h5_damage.cc h5_detail.cc h5_image.cc h5_repair.cc h5_seal.cc h5_tree.cc
  HEADERS h5.h h5_damage.h h5_detail.h h5_image.h h5_repair.h h5_seal.h h5_tree.h
  DEPS HDF5::HDF5 ZLIB::ZLIB airpilot_common)
