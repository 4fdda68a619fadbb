// The AirPilot task on a drone at rest: action mapping, observations on hand-made measurements,
// and the task's judgement of hand-made physics results.
#include "envs/airpilot_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/envs/mujoco_test_support.h"

namespace airpilot {
namespace {

using Eigen::Vector3d;
using testing::MujocoTest;
using testing::SharedScene;
using testing::TestConfig;

class AirPilotTaskTest : public MujocoTest {
 protected:
  // A drone and the task from `c`, reset: the drone hovers at (0, 0, 1), the target is
  // (5, 5, 1.5).
  void Make(const EnvConfig& c) {
    drone_ = std::make_unique<Drone>(SharedScene(), c.model, c.cascade, c.disturbances,
                                     c.task.agent_rate_hz);
    task_ = std::make_unique<AirPilotTask>(c.task, c.reward);
    drone_->Seed(3);
    task_->Seed(3);
    obs_.assign(task_->observation_size(), -1.0f);
    task_->Reset(*drone_, obs_.data());
  }
  static disturbances::Measurement Meas(const Vector3d& p, const Vector3d& v) {
    disturbances::Measurement m;
    m.position = p;
    m.velocity = v;
    m.attitude = Eigen::Quaterniond::Identity();
    m.body_rates = Vector3d::Zero();
    return m;
  }
  std::unique_ptr<Drone> drone_;
  std::unique_ptr<AirPilotTask> task_;
  std::vector<float> obs_;
};

TEST_F(AirPilotTaskTest, PaperObservationOfAHandMadeMeasurement) {
  Make(TestConfig());
  ASSERT_EQ(obs_.size(), 3u);
  EXPECT_FLOAT_EQ(obs_[0], static_cast<float>(Vector3d(5, 5, 0.5).norm()));
  // At (1, 1, 1.5) moving +x at 1 m/s: e = (4, 4, 0), dPE/dt = -e.v / |e|.
  task_->WriteObservation(Meas(Vector3d(1, 1, 1.5), Vector3d(1, 0, 0)), obs_.data());
  const double pe = std::sqrt(32.0);
  EXPECT_FLOAT_EQ(obs_[0], static_cast<float>(pe));
  EXPECT_FLOAT_EQ(obs_[1], static_cast<float>(-4.0 / pe));
  EXPECT_FLOAT_EQ(obs_[2], 0.0f);
  // At the target the rate is 0, not 0 / 0.
  task_->WriteObservation(Meas(Vector3d(5, 5, 1.5), Vector3d(1, 0, 0)), obs_.data());
  EXPECT_FLOAT_EQ(obs_[0], 0.0f);
  EXPECT_FLOAT_EQ(obs_[1], 0.0f);
}

TEST_F(AirPilotTaskTest, RichObservationOfAHandMadeMeasurement) {
  EnvConfig c = TestConfig();
  c.task.observation = "rich";
  Make(c);
  ASSERT_EQ(obs_.size(), 12u);
  disturbances::Measurement m = Meas(Vector3d(1, 2, 1), Vector3d(0.5, -0.25, 0));
  // Rolled 90 degrees about x (FLU -> ENU): the body z axis points along world -y.
  m.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()));
  task_->WriteObservation(m, obs_.data());
  const float expected[12] = {4, 3, 0.5f, -0.5f, 0.25f, 0, 0, 0, 0, 0, -1, 0};
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(obs_[i], expected[i], 1e-6) << i;
}

TEST_F(AirPilotTaskTest, NonFiniteMeasurementsGiveZerosNotNaN) {
  Make(TestConfig());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  task_->WriteObservation(Meas(Vector3d(nan, 0, 1), Vector3d::Zero()), obs_.data());
  for (float v : obs_) EXPECT_EQ(v, 0.0f);
}

TEST_F(AirPilotTaskTest, GainsActionMapsToTheRangesAndTheGainLaw) {
  const EnvConfig c = TestConfig();
  Make(c);
  uint32_t flags = 0;
  const float action[3] = {1.0f, -1.0f, 0.0f};
  task_->ApplyAction(action, *drone_, flags);
  EXPECT_EQ(flags, 0u);
  const PidGains& g = task_->state().gains;
  EXPECT_EQ(g.kp, c.task.kp_max);
  EXPECT_EQ(g.ki, c.task.ki_min);
  EXPECT_EQ(g.kd, 0.5 * (c.task.kd_min + c.task.kd_max));
  // At rest at (0, 0, 1): v = Kp e normalised by Eq. 7, e = (5, 5, 0.5).
  const Vector3d e(5, 5, 0.5);
  const Vector3d expected = NormalizeVelocity(c.task.kp_max * e, c.task.velocity_limit);
  EXPECT_EQ(drone_->state().velocity_setpoint, expected);
  EXPECT_LT(expected.norm(), c.task.velocity_limit);
}

TEST_F(AirPilotTaskTest, PerAxisNormalisationIsFasterOnTheDiagonal) {
  EnvConfig c = TestConfig();
  const float action[3] = {1.0f, -1.0f, 0.0f};
  uint32_t flags = 0;
  Make(c);
  task_->ApplyAction(action, *drone_, flags);
  const Vector3d vector = drone_->state().velocity_setpoint;
  c.task.velocity_norm = "per_axis";
  Make(c);
  task_->ApplyAction(action, *drone_, flags);
  const Vector3d per_axis = drone_->state().velocity_setpoint;
  // e = (5, 5, 0.5) at Kp = 3: per axis each of x and y asks 15 / 16 m/s, together 1.33 m/s.
  EXPECT_NEAR(per_axis.x(), 15.0 / 16.0, 1e-12);
  EXPECT_NEAR(per_axis.z(), 1.5 / 2.5, 1e-12);
  EXPECT_GT(per_axis.norm(), 1.3);
  EXPECT_LT(vector.norm(), 1.0);
}

// The error integral winds up without a limit; with one it (and the observed int PE) saturates:
// on this 7.1 m leg a limit of 1 m s is reached after 4 agent steps.
TEST_F(AirPilotTaskTest, IntegralLimitBoundsTheObservedIntegralAndZeroLiftsIt) {
  for (double limit : {1.0, 0.0}) {
    EnvConfig c = TestConfig();
    c.task.integral_limit = limit;
    Make(c);
    const DroneStepResult physics;
    StepInfo info;
    for (int k = 0; k < 20; ++k) task_->Evaluate(*drone_, physics, 7.0, info);
    task_->WriteObservation(drone_->measurement(), obs_.data());
    const double pe = (Vector3d(5, 5, 1.5) - drone_->measurement().position).norm();
    if (limit > 0.0) {
      EXPECT_FLOAT_EQ(obs_[2], 1.0f);
      EXPECT_NEAR(task_->state().error_integral.norm(), 1.0, 1e-12);
    } else {
      EXPECT_NEAR(obs_[2], 20 * 0.04 * pe, 0.05);
      EXPECT_GT(task_->state().error_integral.norm(), 5.0);
    }
  }
}

TEST_F(AirPilotTaskTest, VelocityMpsActionIsTheSetpointUnscaledAndUnbounded) {
  EnvConfig c = TestConfig();
  c.task.action_mode = "velocity_mps";
  Make(c);
  uint32_t flags = 0;
  const float action[3] = {4.0f, -2.5f, 0.5f};
  task_->ApplyAction(action, *drone_, flags);
  EXPECT_EQ(flags, 0u);
  EXPECT_EQ(drone_->state().velocity_setpoint, Vector3d(4.0, -2.5, 0.5));
  core::EnvSpec spec = core::EnvSpec::Unbounded(3, 3, 1000);
  SetActionBounds(c.task, spec);
  EXPECT_EQ(spec.action_high[0], std::numeric_limits<float>::infinity());
}

TEST_F(AirPilotTaskTest, ClippedAndNonFiniteActionsAreFlagged) {
  const EnvConfig c = TestConfig();
  Make(c);
  uint32_t flags = 0;
  const float action[3] = {5.0f, std::numeric_limits<float>::quiet_NaN(), -3.0f};
  task_->ApplyAction(action, *drone_, flags);
  EXPECT_EQ(flags, kActionClipped | kActionInvalid);
  EXPECT_EQ(task_->state().gains.kp, c.task.kp_max);
  EXPECT_EQ(task_->state().gains.ki, 0.5 * (c.task.ki_min + c.task.ki_max));  // NaN: mid-range
  EXPECT_EQ(task_->state().gains.kd, c.task.kd_min);
}

TEST_F(AirPilotTaskTest, VelocityActionScalesByTheLimitAndTanhNeverClips) {
  EnvConfig c = TestConfig();
  c.task.action_mode = "velocity";
  c.task.velocity_limit = 2.0;
  Make(c);
  uint32_t flags = 0;
  const float action[3] = {0.5f, -2.0f, 0.0f};
  task_->ApplyAction(action, *drone_, flags);
  EXPECT_EQ(flags, kActionClipped);
  EXPECT_EQ(drone_->state().velocity_setpoint, Vector3d(1.0, -2.0, 0.0));

  c.task.action_squash = "tanh";
  Make(c);
  flags = 0;
  task_->ApplyAction(action, *drone_, flags);
  EXPECT_EQ(flags, 0u);
  EXPECT_EQ(drone_->state().velocity_setpoint,
            Vector3d(std::tanh(0.5), std::tanh(-2.0), 0.0) * 2.0);
}

TEST_F(AirPilotTaskTest, PositionActionIsClippedToTheArenaAndNaNHolds) {
  EnvConfig c = TestConfig();
  c.task.action_mode = "position";
  Make(c);
  uint32_t flags = 0;
  const float action[3] = {20.0f, 1.0f, std::numeric_limits<float>::infinity()};
  task_->ApplyAction(action, *drone_, flags);
  EXPECT_EQ(flags, kActionClipped | kActionInvalid);
  // x clipped to the arena, z held at the measured height.
  EXPECT_EQ(drone_->state().position_setpoint, Vector3d(c.task.arena_max[0], 1.0, 1.0));
}

TEST(ActionBoundsTest, TheSpecHoldsTheRangeEachModeAppliesWithoutClipping) {
  const auto spec_of = [](const std::string& mode, const std::string& squash) {
    TaskParams task;
    task.action_mode = mode;
    task.action_squash = squash;
    core::EnvSpec spec = core::EnvSpec::Unbounded(3, 3, 10);
    SetActionBounds(task, spec);
    return spec;
  };
  for (const char* mode : {"gains", "velocity"}) {
    const core::EnvSpec clip = spec_of(mode, "clip");
    EXPECT_EQ(clip.action_low, std::vector<float>(3, -1.0f)) << mode;
    EXPECT_EQ(clip.action_high, std::vector<float>(3, 1.0f)) << mode;
    EXPECT_FALSE(spec_of(mode, "tanh").HasActionBounds()) << mode;  // every real maps in
  }
  const core::EnvSpec position = spec_of("position", "clip");
  const TaskParams defaults;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(position.action_low[i], static_cast<float>(defaults.arena_min[i]));
    EXPECT_EQ(position.action_high[i], static_cast<float>(defaults.arena_max[i]));
  }
}

TEST_F(AirPilotTaskTest, DivergedPhysicsTruncatesWithZeroReward) {
  Make(TestConfig());
  StepInfo info;
  DroneStepResult physics;
  physics.diverged = true;
  const core::StepResult r = task_->Evaluate(*drone_, physics, task_->distance_to_target(), info);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_TRUE(info.flags & kDiverged);
  // Diverged on the leg's first step: the leg is still reported (an evaluation of a diverging
  // model must not come out with no legs), diverged, with no navigation error rather than 0.
  ASSERT_TRUE(info.flags & kLegDone);
  EXPECT_TRUE(info.leg.diverged);
  EXPECT_FALSE(info.leg.settled);
  EXPECT_FALSE(info.leg.crashed);
  EXPECT_TRUE(std::isnan(info.leg.nav_error_m));
  EXPECT_EQ(info.episode_length, 1);
}

TEST_F(AirPilotTaskTest, InvalidActionsAreCountedInTheLeg) {
  EnvConfig c = TestConfig();
  c.task.episode_steps = 3;
  Make(c);
  const DroneStepResult physics;
  StepInfo info;
  for (uint32_t flags : {uint32_t{kActionInvalid}, uint32_t{0}, uint32_t{kActionInvalid}}) {
    info.flags = flags;  // what ApplyAction left for this step
    task_->Evaluate(*drone_, physics, task_->distance_to_target(), info);
  }
  ASSERT_TRUE(info.flags & kLegDone);
  EXPECT_EQ(info.leg.invalid_actions, 2);
  EXPECT_FALSE(info.leg.diverged);
  EXPECT_TRUE(std::isfinite(info.leg.nav_error_m));
}

TEST_F(AirPilotTaskTest, ContactTerminatesAsACrash) {
  Make(TestConfig());
  StepInfo info;
  DroneStepResult physics;
  physics.contact_geom = 0;
  const core::StepResult r = task_->Evaluate(*drone_, physics, task_->distance_to_target(), info);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_TRUE(info.flags & kCrashed);
  EXPECT_TRUE(info.leg.crashed);
}

TEST_F(AirPilotTaskTest, EpisodeEndsAtItsStepLimit) {
  EnvConfig c = TestConfig();
  c.task.episode_steps = 3;
  Make(c);
  StepInfo info;
  const DroneStepResult physics;
  for (int k = 0; k < 2; ++k) {
    const core::StepResult r = task_->Evaluate(*drone_, physics, 1.0, info);
    EXPECT_FALSE(r.terminated || r.truncated);
  }
  EXPECT_TRUE(task_->Evaluate(*drone_, physics, 1.0, info).truncated);
}

// The step a leg settles on, in Evaluate's stage order: the leg is reported and rewarded as the
// finished leg (the dense reward's progress to its own target, not the next one's), and with
// random targets the next leg begins there with zero integrals, this step's error not in them.
TEST_F(AirPilotTaskTest, ASettlingStepRewardsTheFinishedLegAndBeginsTheNextWithZeroIntegrals) {
  EnvConfig c = TestConfig();
  c.task.settle_steps = 3;
  c.reward.variant = "dense";
  Make(c);
  const Vector3d here = drone_->position();
  const Vector3d near = here + Vector3d(0.05, 0, 0);  // inside the 0.1 m tolerance
  task_->SetTarget(near, *drone_, obs_.data());
  const DroneStepResult physics;
  StepInfo info;
  for (int k = 0; k < 2; ++k) {
    info = {};
    task_->Evaluate(*drone_, physics, 0.05, info);
    EXPECT_FALSE(info.flags & kSettled) << k;
  }
  EXPECT_GT(task_->state().pe_integral, 0.0);  // integrated while the leg lasted
  info = {};
  const core::StepResult r = task_->Evaluate(*drone_, physics, 0.05, info);
  ASSERT_TRUE(info.flags & kSettled);
  ASSERT_TRUE(info.flags & kLegDone);
  EXPECT_TRUE(info.leg.settled);
  EXPECT_EQ(info.leg.leg_index, 1);
  EXPECT_EQ(info.leg.target, near);
  StepSummary finished;
  finished.distance_before = 0.05;
  finished.distance_after = (near - here).norm();
  finished.settled = true;
  finished.effective_speed = info.leg.effective_speed_mps;
  finished.dt = task_->agent_dt();
  EXPECT_DOUBLE_EQ(r.reward, ComputeReward(c.reward, finished));
  EXPECT_FALSE(r.terminated || r.truncated);
  // The next leg: a new random target, at least min_target_distance away, and zero integrals.
  EXPECT_EQ(task_->state().leg_index, 2);
  EXPECT_GE((task_->target() - here).norm(), c.task.min_target_distance);
  EXPECT_EQ(task_->state().error_integral, Vector3d::Zero());
  EXPECT_EQ(task_->state().pe_integral, 0.0);
}

}  // namespace
}  // namespace airpilot
