// Every controller flies the track task: the fixed baselines, tuned-pid tuned for tracking, and a
// PPO policy trained on the registry's track VecEnv flown as airpilot and as its steady-state
// gains.
#include "experiments/run/track_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "agents/ppo/ppo_trainer.h"
#include "experiments/config/controllers.h"
#include "experiments/config/env_setup.h"

namespace airpilot {
namespace {

TrackParams Circle(double period) {
  TrackParams t;
  t.shape = "circle";
  t.size = 1.5;
  t.period = period;
  t.laps = 1.5;
  return t;
}

TEST(TrackEvaluationTest, EachFixedBaselineTracksACircleInCalmAir) {
  RunConfig config = ReadRunConfig("", {"baselines.tune_budget=8", "baselines.tune_targets=1",
                                        "baselines.tune_population=4", "baselines.tune_elites=2"});
  const auto model = LoadModel(config.env);
  const TrackParams track = Circle(12.0);  // 0.79 m/s
  for (const std::string& name : ControllerNames(/*with_policy=*/false)) {
    const TrackEvaluationResult r =
        EvaluateTrack(model, config.env, track,
                      MakeTrackController(name, model, config.env, track, config.baselines), 2, 7);
    ASSERT_EQ(r.episodes.size(), 2u) << name;
    EXPECT_EQ(r.summary.crash_share, 0.0) << name;
    EXPECT_EQ(r.summary.diverged_share, 0.0) << name;
    EXPECT_EQ(r.episodes[0].laps, 1) << name;
    EXPECT_NEAR(r.episodes[0].duration_s, 18.0, 1e-9) << name;
    EXPECT_LT(r.summary.rms_error_after_first_lap_m, 0.5) << name;
    EXPECT_GT(r.summary.rms_error_after_first_lap_m, 0.0) << name;
  }
}

TEST(TrackEvaluationTest, Px4DefaultWithTheVelocityFeedForwardLagsLess) {
  RunConfig config = ReadRunConfig("", {});
  const auto model = LoadModel(config.env);
  TrackParams track = Circle(8.0);  // 1.18 m/s: PX4's position P alone lags by v / MPC_XY_P
  double rms[2];
  for (bool ff : {false, true}) {
    track.feed_forward = ff;
    rms[ff] =
        EvaluateTrack(
            model, config.env, track,
            MakeTrackController("px4-default", model, config.env, track, config.baselines), 1, 3)
            .summary.rms_error_after_first_lap_m;
  }
  EXPECT_LT(rms[1], 0.5 * rms[0]) << rms[1] << " vs " << rms[0];
}

TEST(TrackEvaluationTest, TunedPidIsNeverWorseThanTheDefaultsOnItsTuningEpisodes) {
  RunConfig config = ReadRunConfig("", {"baselines.tune_budget=12", "baselines.tune_targets=1",
                                        "baselines.tune_population=6", "baselines.tune_elites=2"});
  const auto model = LoadModel(config.env);
  const TrackParams track = Circle(8.0);
  const agents::GainTunerResult tuned =
      TuneTrackingPidGains(model, config.env, track, config.baselines);
  const TrackSummary defaults =
      EvaluateTrack(model, config.env, track,
                    MakeTrackController("fixed-pid", model, config.env, track, config.baselines), 1,
                    static_cast<uint64_t>(config.baselines.tune_seed))
          .summary;
  EXPECT_GE(tuned.best_score, -defaults.rms_error_m);
  EXPECT_EQ(tuned.evaluations, 12);
}

TEST(TrackEvaluationTest, PpoTrainsOnTheRegistrysTrackEnvAndFliesAsAirpilotAndSteadyState) {
  RunConfig config = ReadRunConfig("", {"train.task=track", "track.shape=circle", "track.size=1.5",
                                        "track.period=4", "track.laps=1", "vec_env.num_envs=2"});
  const EnvEntry& entry = config.env_entry();
  ASSERT_EQ(entry.name, "track");
  const auto model = LoadModel(config.env);
  const std::unique_ptr<core::VectorEnv> vec =
      entry.make_vec_env(config, model, entry.vec_env_options(config));
  EXPECT_EQ(vec->spec().max_episode_steps, 100);  // 1 lap x 4 s x 25 Hz
  EXPECT_EQ(vec->spec().max_episode_steps, entry.spec(config).max_episode_steps);
  const EnvConfig& env = config.env;
  const TrackParams& track = config.track;
  agents::PpoParams ppo;
  ppo.n_steps = 128;
  ppo.batch_size = 64;
  ppo.n_epochs = 2;
  auto trainer = std::make_shared<agents::PpoTrainer>(vec->spec().observation_size,
                                                      vec->spec().action_size, 2, ppo);
  int64_t episodes = 0;
  trainer->Learn(*vec, 512, [&](const agents::PpoStats& s) {
    episodes = s.episodes;
    return true;
  });
  EXPECT_EQ(trainer->timesteps(), 512);
  EXPECT_GE(episodes, 4);  // 100-step episodes, auto-reset by the VecEnv
  const PolicyFunction policy = PolicyOf(trainer);
  for (const char* name : {"airpilot", "steady-state"}) {
    const TrackEvaluationResult r = EvaluateTrack(
        model, env, track, MakeTrackController(name, model, env, track, config.baselines, policy),
        1, 11);
    ASSERT_EQ(r.episodes.size(), 1u) << name;
    EXPECT_TRUE(std::isfinite(r.summary.rms_error_m)) << name;
    EXPECT_EQ(r.episodes[0].invalid_actions, 0) << name;
  }
  // The steady-state gains lie in the gains box: they are what the policy flew.
  const agents::Gains g = TrackSteadyStateGains(policy, model, env, track, 1, 11);
  EXPECT_GE(g[0], env.task.kp_min);
  EXPECT_LE(g[0], env.task.kp_max);
  EXPECT_GE(g[2], env.task.kd_min);
  EXPECT_LE(g[2], env.task.kd_max);
  EXPECT_THROW(MakeTrackController("airpilot", model, env, track, config.baselines), BadInputError);
}

}  // namespace
}  // namespace airpilot
