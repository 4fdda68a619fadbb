#include "experiments/run/bench.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "experiments/config/env_setup.h"

namespace airpilot {
namespace {

// The flight reference steps copies of the env's states: a copy must step to exactly the same
// numbers, contacts (the warm start) and applied forces (the drone's drag) included.
TEST(BenchTest, ACopiedStateStepsToTheSameNumbers) {
  EnvConfig config;
  const std::shared_ptr<const QuadrotorModel> model = LoadModel(config);
  const mjModel* m = model->model();
  mjData* flying = mj_makeData(m);
  mjData* copy = mj_makeData(m);
  mjData* stale = mj_makeData(m);
  mj_resetDataKeyframe(m, flying, model->ids().hover_key);
  // Low and tilted, uneven rotors too weak to lift, a push: it rests on the floor, in contact.
  flying->qpos[model->ids().qpos_adr + 2] = 0.08;
  flying->qpos[model->ids().qpos_adr + 4] = 0.2;
  for (int i = 0; i < m->nu; ++i) flying->ctrl[i] = 0.3 + 0.4 * i;
  for (int step = 0; step < 150; ++step) {
    flying->qfrc_applied[model->ids().qvel_adr] = 0.3 * std::sin(0.1 * step);
    mj_step(m, flying);
  }
  ASSERT_GT(flying->ncon, 0) << "the test wants contacts, for the warm start";
  CopyReferenceState(m, flying, copy);
  // A data that only shares the positions and velocities drifts apart: the rest matters.
  mj_resetDataKeyframe(m, stale, model->ids().hover_key);
  std::copy_n(flying->qpos, m->nq, stale->qpos);
  std::copy_n(flying->qvel, m->nv, stale->qvel);
  for (int step = 0; step < 40; ++step) {
    mj_step(m, flying);
    mj_step(m, copy);
    mj_step(m, stale);
  }
  for (int i = 0; i < m->nq; ++i) EXPECT_EQ(copy->qpos[i], flying->qpos[i]) << "qpos " << i;
  for (int i = 0; i < m->nv; ++i) EXPECT_EQ(copy->qvel[i], flying->qvel[i]) << "qvel " << i;
  double stale_gap = 0.0;
  for (int i = 0; i < m->nv; ++i)
    stale_gap = std::max(stale_gap, std::abs(stale->qvel[i] - flying->qvel[i]));
  EXPECT_GT(stale_gap, 1e-6);
  mj_deleteData(flying);
  mj_deleteData(copy);
  mj_deleteData(stale);
}

}  // namespace
}  // namespace airpilot
