// HDF5 status codes and error stack -> std::runtime_error / CorruptFileError carrying HDF5's
// innermost message: the checks the files of this room (experiments/hdf5) share, not for others.
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

namespace airpilot::h5 {

// HDF5 prints its error stack to stderr by default; we report through exceptions instead.
// The switch is per-thread state of the library, so it is set before each entry point.
void Silence();

// The innermost message of HDF5's error stack, for the exception text.
std::string LastHdf5Message();

[[noreturn]] void Fail(const std::string& what);
hid_t Check(hid_t id, const std::string& what);
void CheckStatus(herr_t status, const std::string& what);

// A read that fails on a complete, sealed file means damaged bytes: bad input, not our error.
void CheckRead(herr_t status, const std::string& what);

// The attribute names of a group or dataset, sorted.
std::vector<std::string> AttributeNamesOf(hid_t object, const std::string& where);

}  // namespace airpilot::h5
