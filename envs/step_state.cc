#include "envs/step_state.h"

#include <algorithm>

namespace airpilot {
namespace {

// Copies n numbers from in to `to` and returns where the next field starts.
const mjtNum* Take(const mjtNum* in, int n, mjtNum* to) {
  std::copy_n(in, n, to);
  return in + n;
}

}  // namespace

int StepStateSize(const mjModel* m) { return 1 + m->nq + 2 * m->nv + m->na + m->nu; }

void SaveStepState(const mjModel* m, const mjData* d, mjtNum* out) {
  *out++ = d->time;
  out = std::copy_n(d->qpos, m->nq, out);
  out = std::copy_n(d->qvel, m->nv, out);
  out = std::copy_n(d->act, m->na, out);
  out = std::copy_n(d->qacc_warmstart, m->nv, out);
  std::copy_n(d->ctrl, m->nu, out);
}

void LoadStepState(const mjModel* m, const mjtNum* in, mjData* d) {
  d->time = *in++;
  in = Take(in, m->nq, d->qpos);
  in = Take(in, m->nv, d->qvel);
  in = Take(in, m->na, d->act);
  in = Take(in, m->nv, d->qacc_warmstart);
  Take(in, m->nu, d->ctrl);
}

}  // namespace airpilot
