// Two groups of open files -> every attribute and dataset under them read whole (HDF5 decoding and
// checksumming each chunk) -> the first damaged object, or the first place where the trees differ.
#pragma once

#include <set>
#include <string>

#include "experiments/hdf5/h5.h"

namespace airpilot::h5 {

// Reads every attribute and dataset under `group` (decoding each chunk, so Fletcher-32 checks
// every byte of data); throws CorruptFileError naming the first object that fails.
void VerifyTree(const Group& group);

// The first place where the trees under two groups differ, as its path below them ("/runs/X/
// evaluation/returns", "/runs/X@seed", with "(in one only)" for a child or attribute that one
// lacks); "" when they hold the same data: the same children, attributes and datasets, of the
// same types and shapes, with the same values (bytes; NaNs of the same bits are equal).
// Attributes named in skip_attributes are left out on the two groups themselves (not below).
// Reads every byte of both (CorruptFileError naming the first object that fails).
std::string FirstDifference(const Group& a, const Group& b,
                            const std::set<std::string>& skip_attributes = {});

}  // namespace airpilot::h5
