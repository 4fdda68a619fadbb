// The bytes of a file whose seal is broken -> HDF5's own checksums walked in a forked child (a
// crash there only means "not located") -> a sentence naming the damaged object, for the error.
#pragma once

#include <string>

namespace airpilot::h5 {

// Where a file whose seal is broken is damaged, as far as HDF5's own checksums tell: the first
// object that fails, or a sentence saying why it could not be located.
std::string LocateDamageInChild(const std::string& path, std::string bytes);

}  // namespace airpilot::h5
