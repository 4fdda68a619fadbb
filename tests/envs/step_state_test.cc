// The step state's flat array: every field there and back, in a fixed order.
#include "envs/step_state.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/envs/mujoco_test_support.h"

namespace airpilot {
namespace {

using testing::MujocoTest;
using testing::SharedScene;

class StepStateTest : public MujocoTest {};

// Distinct numbers in every field of d's step state, and zeros in a second data: a field that
// Save or Load left out, or put in the wrong place, shows as a mismatch.
TEST_F(StepStateTest, EveryFieldRoundTripsIntoAnotherData) {
  const mjModel* m = SharedScene()->model();
  mjData* from = mj_makeData(m);
  mjData* to = mj_makeData(m);
  double value = 1.0;
  auto fill = [&value](mjtNum* p, int n) {
    for (int i = 0; i < n; ++i) p[i] = value++;
  };
  from->time = value++;
  fill(from->qpos, m->nq);
  fill(from->qvel, m->nv);
  fill(from->act, m->na);
  fill(from->qacc_warmstart, m->nv);
  fill(from->ctrl, m->nu);
  ASSERT_EQ(StepStateSize(m), static_cast<int>(value) - 1);

  std::vector<mjtNum> flat(StepStateSize(m), -1.0);
  SaveStepState(m, from, flat.data());
  for (int i = 0; i < StepStateSize(m); ++i) EXPECT_EQ(flat[i], i + 1.0) << "position " << i;

  LoadStepState(m, flat.data(), to);
  EXPECT_EQ(to->time, from->time);
  for (int i = 0; i < m->nq; ++i) EXPECT_EQ(to->qpos[i], from->qpos[i]) << "qpos " << i;
  for (int i = 0; i < m->nv; ++i) EXPECT_EQ(to->qvel[i], from->qvel[i]) << "qvel " << i;
  for (int i = 0; i < m->na; ++i) EXPECT_EQ(to->act[i], from->act[i]) << "act " << i;
  for (int i = 0; i < m->nv; ++i) {
    EXPECT_EQ(to->qacc_warmstart[i], from->qacc_warmstart[i]) << "qacc_warmstart " << i;
  }
  for (int i = 0; i < m->nu; ++i) EXPECT_EQ(to->ctrl[i], from->ctrl[i]) << "ctrl " << i;
  mj_deleteData(from);
  mj_deleteData(to);
}

// Data to data, without the flat array: the same fields, and the flat arrays of both agree.
TEST_F(StepStateTest, CopyMatchesSaveAndLoad) {
  const mjModel* m = SharedScene()->model();
  mjData* from = mj_makeData(m);
  mjData* to = mj_makeData(m);
  from->time = 0.5;
  for (int i = 0; i < m->nq; ++i) from->qpos[i] = 1.0 + i;
  for (int i = 0; i < m->nv; ++i) from->qvel[i] = 100.0 + i, from->qacc_warmstart[i] = 200.0 + i;
  for (int i = 0; i < m->na; ++i) from->act[i] = 300.0 + i;
  for (int i = 0; i < m->nu; ++i) from->ctrl[i] = 400.0 + i;
  CopyStepState(m, from, to);
  std::vector<mjtNum> a(StepStateSize(m)), b(StepStateSize(m));
  SaveStepState(m, from, a.data());
  SaveStepState(m, to, b.data());
  EXPECT_EQ(a, b);
  EXPECT_EQ(b[0], 0.5);
  EXPECT_EQ(b[1], 1.0);
  EXPECT_EQ(b.back(), 400.0 + m->nu - 1);
  mj_deleteData(from);
  mj_deleteData(to);
}

}  // namespace
}  // namespace airpilot
