#include "envs/step_state.h"

#include <algorithm>

namespace airpilot {

int StepStateSize(const mjModel* m) {
  int n = 1;  // time
  ForEachStepArray(m, [&n](auto, int count) { n += count; });
  return n;
}

void SaveStepState(const mjModel* m, const mjData* d, mjtNum* out) {
  *out++ = d->time;
  ForEachStepArray(m, [&](auto field, int n) { out = std::copy_n(d->*field, n, out); });
}

void LoadStepState(const mjModel* m, const mjtNum* in, mjData* d) {
  d->time = *in++;
  ForEachStepArray(m, [&](auto field, int n) {
    std::copy_n(in, n, d->*field);
    in += n;
  });
}

void CopyStepState(const mjModel* m, const mjData* from, mjData* to) {
  to->time = from->time;
  ForEachStepArray(m, [&](auto field, int n) { std::copy_n(from->*field, n, to->*field); });
}

}  // namespace airpilot
