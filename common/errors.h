// What an error means decides the exit code: BadInputError (a file, flag, config or damaged or
// foreign file the user gave) -> exit 2 naming the place; std::logic_error (a caller broke a
// function's contract: a bug) -> exit 1, "internal error"; anything else (failure while running)
// -> exit 1. The Python module raises ValueError for BadInputError, RuntimeError for the rest.
#pragma once

#include <stdexcept>

namespace airpilot {

// Bad input, found where it is read; what() names the place (file, line, key, flag).
class BadInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace airpilot
