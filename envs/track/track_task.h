// TrackTask: action (gains, velocity or position) + the reference at this time -> drone
// setpoint (the reference velocity as an optional feed-forward); after the drone's physics
// steps -> error to the reference, laps, reward, terminated / truncated; -> observation.
// The `track` task on a Drone it does not own; it never touches MuJoCo itself.
//
// The gain law is AirPilot's (envs/task_agent_io.h, Eq. 6/7) on the moving reference: the error
// is e = p_ref(t) - p and its rate de/dt = v_ref(t) - v, which is the fixed-target law fed the
// measurement relative to the reference (RelativeMeasurement). With track.feed_forward the
// reference velocity is added to the setpoint (gains / velocity modes) or given to PX4 as its
// velocity feed-forward (position mode): our extension, the paper's law has none.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/binary_io.h"
#include "common/rng.h"
#include "envs/airpilot_task.h"
#include "envs/core/env.h"
#include "envs/core/episode_tally.h"
#include "envs/core/task.h"
#include "envs/drone.h"
#include "envs/reward.h"
#include "envs/task_agent_io.h"
#include "envs/task_params.h"
#include "envs/track/reference_path.h"
#include "envs/track/track_metrics.h"
#include "envs/track/track_params.h"
#include "envs/track/track_reward.h"

namespace airpilot {

// Flags are StepFlag's (envs/airpilot_task.h): kActionClipped, kActionInvalid, kDiverged,
// kCrashed, kOutOfBounds; kLegDone marks the step the episode ended on, with its metrics.
struct TrackStepInfo {
  uint32_t flags = 0;
  TrackMetrics metrics;         // the episode's, valid when flags & kLegDone
  bool lap_done = false;        // the reference finished a lap at this step's end
  double episode_return = 0.0;  // so far (the whole episode's when it ended)
  int episode_length = 0;       // agent steps so far

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.flags, s.metrics, s.lap_done, s.episode_return, s.episode_length);
  }
};

// Everything of the task that changes while it runs: copied to save and restore.
struct TrackTaskState {
  Rng rng;  // the drone's per-episode randomisation (the reference itself is deterministic)
  TrackTracker tracker;
  Eigen::Vector3d error_integral = Eigen::Vector3d::Zero();  // m s, ENU
  double pe_integral = 0.0;                                  // m s, of the scalar PE
  PidGains gains;                                            // the gains in use (gains mode)
  core::EpisodeTally episode;                                // return and agent steps so far
  int step = 0;                                              // agent steps since Reset
  int episode_index = 0;
  double total_energy_j = 0.0;

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.rng, s.tracker, s.error_integral, s.pe_integral, s.gains, s.episode, s.step,
          s.episode_index, s.total_energy_j);
  }
};

// A core::Task on the Drone (envs/core/task.h): the env registry's "track".
class TrackTask {
 public:
  struct Params {
    TaskParams task;      // agent rate, arena, crash tilt, action and observation modes, gains box
    RewardParams reward;  // tilt and crash penalties, Eq. 10's settle_scale
    TrackParams track;

    Params(const TaskParams& t, const RewardParams& r, const TrackParams& k)
        : task(t), reward(r), track(k) {}
    // From a config with [task], [reward] and [track].
    template <typename Config>
    requires requires(const Config& c) {
      c.task.agent_rate_hz;
      c.reward;
      c.track.period;
    }
    explicit Params(const Config& config)
        : task(config.task), reward(config.reward), track(config.track) {}
  };
  using State = TrackTaskState;
  using Info = TrackStepInfo;
  using Metrics = TrackMetrics;  // one row per episode
  struct Before {};              // Evaluate needs nothing from before the physics steps

  // `track` must have passed TrackParams::Validate(task).
  TrackTask(const TaskParams& task, const RewardParams& reward, const TrackParams& track);
  explicit TrackTask(const Params& p) : TrackTask(p.task, p.reward, p.track) {}

  int observation_size() const { return TaskParams::ObservationSize(modes_.observation); }
  static constexpr int action_size() { return TaskParams::kActionSize; }
  // Agent steps of an episode (track.laps x track.period; task.episode_steps is not read).
  int episode_steps() const { return episode_steps_; }
  // As the AirPilot task's (the same action modes): [-1, 1], or the arena in position mode.
  void SetActionBounds(core::EnvSpec& spec) const { airpilot::SetActionBounds(task_, spec); }

  // Seeds the task's stream (stream 0 of `seed`).
  void Seed(uint64_t seed);
  // Resets `drone` hovering at the reference's start (drawing its randomisation from the task's
  // stream), t = 0, and writes the first observation.
  void Reset(Drone& drone, float* observation);
  // The action (action_size() values, unbounded) at the reference of this step's start -> the
  // drone's setpoint; kActionClipped / kActionInvalid into `flags`.
  void ApplyAction(const float* action, Drone& drone, uint32_t& flags);
  // The same, starting the step's `info` (its flags cleared first), as core::Task has it.
  void ApplyAction(const float* action, Drone& drone, TrackStepInfo& info) {
    info.flags = 0;
    info.lap_done = false;
    ApplyAction(action, drone, info.flags);
  }
  Before BeforeStep(const Drone&) const { return {}; }
  // After the drone's physics steps: the step judged (divergence, crash, arena), the error to
  // the reference at the step's end, laps, termination, the episode's metrics when it ends, the
  // reward and the error integral. `info`'s flags already hold ApplyAction's.
  core::StepResult Evaluate(const Drone& drone, const DroneStepResult& physics,
                            TrackStepInfo& info);
  core::StepResult Evaluate(const Drone& drone, const DroneStepResult& physics, const Before&,
                            TrackStepInfo& info) {
    return Evaluate(drone, physics, info);
  }
  // The observation of `meas` against the reference at the current time (the task's
  // observation set: paper (PE, dPE/dt, int PE) or rich, with de/dt = v_ref - v).
  void WriteObservation(const disturbances::Measurement& meas, float* observation) const;
  void WriteObservation(const Drone& drone, float* observation) const {
    WriteObservation(drone.measurement(), observation);
  }

  // The measurement as the fixed-target gain law must see it to track the reference: velocity
  // relative to the reference's (so -velocity is de/dt). What controllers are given too.
  disturbances::Measurement RelativeMeasurement(const disturbances::Measurement& meas) const;

  double time() const { return state_.step * agent_dt_; }        // s, since Reset
  ReferencePoint reference() const { return path_.At(time()); }  // at the current time
  const ReferencePath& path() const { return path_; }
  double agent_dt() const { return agent_dt_; }
  const TrackTaskState& state() const { return state_; }
  void set_state(const TrackTaskState& state) { state_ = state; }
  // The state by its field list (the TASK part of an env's checkpoint).
  void WriteState(BinaryWriter& out) const { out.Field(state_); }
  void ReadState(BinaryReader& in) { in.Field(state_, "env track task state"); }

 private:
  TaskParams task_;
  RewardParams reward_;
  TrackParams track_;
  ReferencePath path_;
  // The config's mode strings, parsed once.
  TaskModes modes_;
  TrackRewardVariant reward_variant_;
  double agent_dt_ = 0.04;
  int episode_steps_ = 1000;
  TrackTaskState state_;
};

static_assert(core::Task<TrackTask, Drone, DroneStepResult>);

}  // namespace airpilot
