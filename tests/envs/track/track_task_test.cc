// The track task on the Clover: the start on the reference, observations and setpoints against
// the moving reference (feed-forward on and off), whole flights whose metrics match the errors
// the test measures itself, and the episode's ends.
#include "envs/track/track_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "tests/envs/mujoco_test_support.h"

namespace airpilot {
namespace {

using Eigen::Vector3d;
using testing::MujocoTest;
using testing::SharedScene;
using testing::TestConfig;

class TrackTaskTest : public MujocoTest {
 protected:
  void Make(const EnvConfig& c, const TrackParams& track) {
    ASSERT_TRUE(track.Validate(c.task).empty());
    drone_ = std::make_unique<Drone>(SharedScene(), c.model, c.cascade, c.disturbances,
                                     c.task.agent_rate_hz);
    task_ = std::make_unique<TrackTask>(c.task, c.reward, track);
    drone_->Seed(5);
    task_->Seed(5);
    obs_.assign(task_->observation_size(), -1.0f);
    task_->Reset(*drone_, obs_.data());
  }
  // One agent step of `action`; the test's own error to the reference at the step's end.
  core::StepResult Step(const float* action, double* error = nullptr) {
    info_ = {};
    task_->ApplyAction(action, *drone_, info_.flags);
    const DroneStepResult physics = drone_->Step();
    const core::StepResult r = task_->Evaluate(*drone_, physics, info_);
    task_->WriteObservation(drone_->measurement(), obs_.data());
    if (error) *error = (drone_->position() - task_->reference().position).norm();
    return r;
  }
  struct Flight {
    TrackMetrics metrics;
    double rms_measured = 0, rms_after_measured = 0, max_measured = 0, total_reward = 0;
    int steps = 0;
    core::StepResult last;
  };
  // Flies `action` until the episode ends, measuring the errors itself.
  Flight Fly(const float* action) {
    Flight f;
    double sum_sq = 0, sum_sq_after = 0;
    int after = 0;
    while (true) {
      double e = 0;
      f.last = Step(action, &e);
      ++f.steps;
      f.total_reward += f.last.reward;
      sum_sq += e * e;
      f.max_measured = std::max(f.max_measured, e);
      if (task_->time() > task_->path().period() + 1e-9) sum_sq_after += e * e, ++after;
      if (f.last.terminated || f.last.truncated) break;
    }
    EXPECT_TRUE(info_.flags & kLegDone);
    f.metrics = info_.metrics;
    f.rms_measured = std::sqrt(sum_sq / f.steps);
    f.rms_after_measured = after ? std::sqrt(sum_sq_after / after) : NAN;
    return f;
  }
  static TrackParams Circle() {
    TrackParams t;
    t.shape = "circle";
    t.size = 1.5;
    t.period = 12.0;  // 0.79 m/s
    t.laps = 2.0;
    return t;
  }
  std::unique_ptr<Drone> drone_;
  std::unique_ptr<TrackTask> task_;
  std::vector<float> obs_;
  TrackStepInfo info_;
};

TEST_F(TrackTaskTest, StartsHoveringOnTheReferenceAndSeesItsVelocityAsTheErrorRate) {
  EnvConfig c = TestConfig();
  c.task.observation = "rich";
  Make(c, TrackParams{});  // figure-eight through (0, 0, 1.5)
  EXPECT_LT((drone_->position() - Vector3d(0, 0, 1.5)).norm(), 1e-9);
  EXPECT_EQ(task_->episode_steps(), 1000);
  const ReferencePoint ref = task_->reference();
  // At rest on the reference: no error, and de/dt = v_ref - v = v_ref.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(obs_[i], 0.0, 1e-6) << i;
    EXPECT_NEAR(obs_[3 + i], ref.velocity[i], 1e-6) << i;
  }
  EXPECT_GT(ref.velocity.norm(), 0.5);
}

TEST_F(TrackTaskTest, GainsModeIsTheGainLawOnTheReferencePlusItsVelocity) {
  for (bool ff : {true, false}) {
    TrackParams t;
    t.feed_forward = ff;
    EnvConfig c = TestConfig();
    Make(c, t);
    const float action[3] = {0.0f, -1.0f, 1.0f};  // Kp 1.55, Ki 0, Kd 2
    uint32_t flags = 0;
    task_->ApplyAction(action, *drone_, flags);
    const ReferencePoint ref = task_->reference();
    const disturbances::Measurement& m = drone_->measurement();
    const Vector3d law =
        GainLawVelocity({1.55, 0.0, 2.0}, ref.position - m.position, ref.velocity - m.velocity,
                        Vector3d::Zero(), c.task.velocity_limit);
    const Vector3d expected = ff ? Vector3d(law + ref.velocity) : law;
    EXPECT_LT((drone_->state().velocity_setpoint - expected).norm(), 1e-12) << ff;
    EXPECT_GT(law.norm(), 0.1);  // the Kd term acts on the reference's motion
    EXPECT_EQ(flags, 0u);
  }
}

TEST_F(TrackTaskTest, PositionModeGivesPx4TheReferenceVelocityAsFeedForward) {
  EnvConfig c = TestConfig();
  c.task.action_mode = "position";
  Make(c, Circle());
  const ReferencePoint ref = task_->reference();
  float action[3];
  for (int i = 0; i < 3; ++i) action[i] = static_cast<float>(ref.position[i]);
  uint32_t flags = 0;
  task_->ApplyAction(action, *drone_, flags);
  EXPECT_LT((drone_->state().position_setpoint - ref.position).norm(), 1e-6);
  EXPECT_LT((drone_->state().velocity_setpoint - ref.velocity).norm(), 1e-12);
  // The cascade flies it: after one step the drone moves along the reference's velocity.
  Step(action);
  EXPECT_GT(drone_->velocity().dot(ref.velocity), 0.0);
}

TEST_F(TrackTaskTest, AFlightsMetricsAreTheErrorsToTheReferenceAtEachStepsEnd) {
  EnvConfig c = TestConfig();
  Make(c, Circle());
  const float action[3] = {0.0f, -1.0f, -1.0f};  // Kp 1.55, Ki 0, Kd 0
  const Flight f = Fly(action);
  EXPECT_EQ(f.steps, 600);  // 2 laps x 12 s x 25 Hz
  EXPECT_TRUE(f.last.truncated);
  EXPECT_FALSE(f.last.terminated);
  EXPECT_EQ(f.metrics.laps, 2);
  EXPECT_NEAR(f.metrics.rms_error_m, f.rms_measured, 1e-12);
  EXPECT_NEAR(f.metrics.max_error_m, f.max_measured, 1e-12);
  EXPECT_NEAR(f.metrics.rms_error_after_first_lap_m, f.rms_after_measured, 1e-12);
  EXPECT_NEAR(f.metrics.duration_s, 24.0, 1e-9);
  EXPECT_GT(f.metrics.energy_j, 0.0);
  EXPECT_FALSE(f.metrics.crashed || f.metrics.diverged);
  // The tracking reward: -error x dt summed, error_weight 1.
  EXPECT_NEAR(f.total_reward, info_.episode_return, 1e-9);
  EXPECT_LT(f.total_reward, 0.0);
  EXPECT_GT(f.total_reward, -f.metrics.max_error_m * 24.0 - 1e-9);
  // It tracks: after the first lap the drone follows within half a metre.
  EXPECT_LT(f.metrics.rms_error_after_first_lap_m, 0.5);
}

TEST_F(TrackTaskTest, FeedForwardTracksBetterThanFeedbackAloneForTheGainLawAndPx4) {
  for (const char* mode : {"gains", "position"}) {
    double rms[2];
    for (bool ff : {false, true}) {
      EnvConfig c = TestConfig();
      c.task.action_mode = mode;
      TrackParams t = Circle();
      t.feed_forward = ff;
      Make(c, t);
      const bool position = std::string(mode) == "position";
      double sum_sq = 0;
      int n = 0;
      for (int k = 0; k < task_->episode_steps(); ++k) {
        float action[3] = {0.0f, -1.0f, -1.0f};
        if (position) {
          const Vector3d p = task_->reference().position;
          for (int i = 0; i < 3; ++i) action[i] = static_cast<float>(p[i]);
        }
        double e = 0;
        const core::StepResult r = Step(action, &e);
        if (task_->time() > t.period) sum_sq += e * e, ++n;
        if (r.terminated || r.truncated) break;
      }
      rms[ff] = std::sqrt(sum_sq / n);
      EXPECT_NEAR(rms[ff], info_.metrics.rms_error_after_first_lap_m, 1e-12);
    }
    // Feedback alone lags the moving reference; the feed-forward removes most of the lag.
    EXPECT_LT(rms[1], 0.6 * rms[0]) << mode << ": " << rms[1] << " vs " << rms[0];
  }
}

TEST_F(TrackTaskTest, PaperRewardPaysOncePerLapOnTheOnTrackSpeed) {
  EnvConfig c = TestConfig();
  c.task.action_mode = "position";
  TrackParams t = Circle();
  t.reward = "paper";
  t.on_track_tolerance = 10.0;  // always on track: each lap pays exp(lap length / period)
  Make(c, t);
  int paid = 0;
  double total = 0;
  for (int k = 0; k < task_->episode_steps(); ++k) {
    const Vector3d p = task_->reference().position;
    const float action[3] = {float(p[0]), float(p[1]), float(p[2])};
    const core::StepResult r = Step(action);
    if (info_.lap_done) ++paid;
    if (r.reward != 0.0) {
      EXPECT_TRUE(info_.lap_done) << k;
    }
    total += r.reward;
  }
  EXPECT_EQ(paid, 2);
  // Chords of 0.04 s steps on the circle: the lap length within 1e-4 relative.
  const double speed = task_->path().lap_length() / t.period;
  EXPECT_NEAR(total, 2 * 10.0 * std::exp(speed), 2 * 10.0 * std::exp(speed) * 1e-3);
}

TEST_F(TrackTaskTest, LeavingTheArenaTerminatesWithTheEpisodesMetrics) {
  EnvConfig c = TestConfig();
  c.task.action_mode = "velocity";
  c.task.arena_max = {3.0, 15.0, 6.0};
  TrackParams t = Circle();
  t.feed_forward = false;
  Make(c, t);
  const float east[3] = {1.0f, 0.0f, 0.0f};
  const Flight f = Fly(east);
  EXPECT_TRUE(f.last.terminated);
  EXPECT_TRUE(info_.flags & kOutOfBounds);
  EXPECT_LT(f.steps, task_->episode_steps());
  EXPECT_NEAR(f.metrics.rms_error_m, f.rms_measured, 1e-12);
}

TEST_F(TrackTaskTest, ANonFiniteActionIsCountedAndHeld) {
  EnvConfig c = TestConfig();
  Make(c, Circle());
  const float bad[3] = {NAN, 0.0f, 0.0f};
  Step(bad);
  EXPECT_TRUE(info_.flags & kActionInvalid);
  const float good[3] = {0.0f, -1.0f, -1.0f};
  Fly(good);
  EXPECT_EQ(info_.metrics.invalid_actions, 1);
}

}  // namespace
}  // namespace airpilot
