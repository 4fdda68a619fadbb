# A thin RAII layer over the HDF5 C library.
airpilot_library(airpilot_hdf5
  SOURCES h5.cc
  HEADERS h5.h
  DEPS HDF5::HDF5)
