# A thin RAII layer over the HDF5 C library; files reach the disk through common/atomic_file.h.
find_package(ZLIB REQUIRED)
airpilot_library(airpilot_hdf5
  SOURCES h5.cc
  HEADERS h5.h
  DEPS HDF5::HDF5 ZLIB::ZLIB airpilot_common)
