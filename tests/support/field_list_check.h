// ExpectFieldListCoversItsType: a struct's field list (common/binary_io.h Field) names every
// member of the struct, checked from the members' offsets, for the tests of each state type.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <tuple>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include "common/binary_io.h"

namespace airpilot::testing {

inline size_t RoundUp(size_t n, size_t alignment) {
  return (n + alignment - 1) / alignment * alignment;
}

// Laid out in the order of their offsets, each listed member starts where the one before ends,
// rounded up to its alignment, and the last one ends where sizeof(T) rounds up to: so no member
// is left out of the list (one that fits whole into the padding before the next member could
// hide; every other leaves a gap). Nested lists are checked the same way; members with their
// own Write / Read are taken whole.
template <typename T>
void ExpectFieldListCoversItsType(const T& value, const std::string& name) {
  if constexpr (binary_io::HasFieldList<T>) {
    std::vector<std::tuple<size_t, size_t, size_t>> members;  // offset, size, alignment
    const auto* base = reinterpret_cast<const unsigned char*>(&value);
    T::Fields(value, [&](const auto&... m) {
      (members.emplace_back(reinterpret_cast<const unsigned char*>(&m) - base, sizeof(m),
                            alignof(std::remove_cvref_t<decltype(m)>)),
       ...);
      (ExpectFieldListCoversItsType(m, name + " > " + typeid(m).name()), ...);
    });
    std::sort(members.begin(), members.end());
    size_t end = 0;
    for (const auto& [offset, size, alignment] : members) {
      EXPECT_EQ(offset, RoundUp(end, alignment))
          << name << ": the bytes " << end << " to " << offset << " are in no listed member";
      end = offset + size;
    }
    EXPECT_EQ(RoundUp(end, alignof(T)), sizeof(T))
        << name << ": the bytes from " << end << " are in no listed member";
  }
}

}  // namespace airpilot::testing
