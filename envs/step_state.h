// Step state: the part of an mjData that changes from step to step and that stepping reads
// (time, qpos, qvel, act, the warm start, ctrl) <-> a flat array or another mjData. One list of
// the fields (ForEachStepArray) serves the env's snapshots and the benchmark's copies, so that
// none of them can leave a field out.
#pragma once

#include <mujoco/mujoco.h>

namespace airpilot {

// Calls f(field, count) for each array of the step state after time, in the flat array's order;
// field is a pointer to the mjData member.
template <typename F>
void ForEachStepArray(const mjModel* m, F&& f) {
  f(&mjData::qpos, m->nq);
  f(&mjData::qvel, m->nv);
  f(&mjData::act, m->na);
  f(&mjData::qacc_warmstart, m->nv);
  f(&mjData::ctrl, m->nu);
}

// Numbers in one step state of model m: 1 + nq + 2 nv + na + nu.
int StepStateSize(const mjModel* m);
// Writes StepStateSize(m) numbers to out.
void SaveStepState(const mjModel* m, const mjData* d, mjtNum* out);
// Reads them back into d.
void LoadStepState(const mjModel* m, const mjtNum* in, mjData* d);
// From one mjData of model m to another, without a flat array in between.
void CopyStepState(const mjModel* m, const mjData* from, mjData* to);

}  // namespace airpilot
