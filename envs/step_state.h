// Step state: the part of an mjData that changes from step to step and that stepping reads
// (time, qpos, qvel, act, the warm start, ctrl) <-> a flat array. One list for the env's
// snapshots and the benchmark's copies, so that neither can leave a field out.
#pragma once

#include <mujoco/mujoco.h>

namespace airpilot {

// Numbers in one step state of model m: 1 + nq + 2 nv + na + nu.
int StepStateSize(const mjModel* m);
// Writes StepStateSize(m) numbers to out.
void SaveStepState(const mjModel* m, const mjData* d, mjtNum* out);
// Reads them back into d.
void LoadStepState(const mjModel* m, const mjtNum* in, mjData* d);

}  // namespace airpilot
