#include "envs/mujoco_errors.h"

#include <cstdio>

namespace airpilot {

void ThrowMuJoCoError(const char* message) { throw MuJoCoError(message ? message : "(none)"); }

void PrintMuJoCoWarning(const char* message) {
  std::fprintf(stderr, "MuJoCo warning: %s\n", message ? message : "(none)");
}

}  // namespace airpilot
