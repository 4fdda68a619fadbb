// MuJoCo's errors and warnings for the process's entry points: MuJoCo reports both through the
// global handlers mju_user_error and mju_user_warning, which only the command's main() and the
// Python module's init set (libraries set no global callbacks), to these two functions:
//   mju_user_error = airpilot::ThrowMuJoCoError;
//   mju_user_warning = airpilot::PrintMuJoCoWarning;
// Without them, MuJoCo 2.2 answers an error (out of memory, a stack overflow) by appending to
// MUJOCO_LOG.TXT in the working folder, printing "Press Enter to exit ...", reading stdin and
// exiting 1; and prints each warning to stdout (into a command's --json output).
#pragma once

#include <stdexcept>
#include <string>

namespace airpilot {

// A MuJoCo error as an exception: the command exits 1 with its message, Python raises
// RuntimeError. The env that raised it is left in an undefined state (drop it).
class MuJoCoError : public std::runtime_error {
 public:
  explicit MuJoCoError(const std::string& message)
      : std::runtime_error("MuJoCo error: " + message) {}
};

// For mju_user_error, which must not return (MuJoCo 2.2 goes on with a null pointer if it does):
// throws MuJoCoError through MuJoCo's frames. That is safe with Debian's libmujoco.so: it is
// built with unwind tables for every function (.eh_frame, GCC's default on x86-64 and arm64),
// its C frames hold no cleanups to skip, and what they had allocated is leaked (an error ends
// the env that raised it). MuJoCo's own model compiler does the same while it compiles (its
// handler throws "engine error: ..." through the engine's C frames back into mj_loadXML).
// tests/envs/mujoco_errors_test.cc throws through mj_step and mj_makeData.
[[noreturn]] void ThrowMuJoCoError(const char* message);

// For mju_user_warning: "MuJoCo warning: ..." on stderr, nothing in the working folder.
void PrintMuJoCoWarning(const char* message);

}  // namespace airpilot
