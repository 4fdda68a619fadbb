// AirPilotTask: action (gains, velocity or position) -> drone setpoint; after the drone's physics
// steps -> reward, leg metrics, settle and next target, terminated / truncated; -> observation.
// The paper's task on a Drone it does not own; it never touches MuJoCo itself.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/binary_io.h"
#include "common/rng.h"
#include "envs/core/env.h"
#include "envs/core/episode_tally.h"
#include "envs/core/task.h"
#include "envs/drone.h"
#include "envs/gain_law.h"
#include "envs/leg_metrics.h"
#include "envs/reward.h"
#include "envs/task_params.h"

namespace airpilot {

// Bits of StepInfo::flags.
enum StepFlag : uint32_t {
  kActionClipped = 1u << 0,  // a finite action component was outside its range and was clipped
  kActionInvalid = 1u << 1,  // a non-finite action component was replaced (by 0 / hold)
  kDiverged = 1u << 2,       // the physics went non-finite: episode and leg truncated
  kCrashed = 1u << 3,        // contact of the drone with the world, or tilt past crash_tilt
  kOutOfBounds = 1u << 4,    // left the arena
  kSettled = 1u << 5,        // the current leg settled on this step
  kLegDone = 1u << 6,        // StepInfo::leg holds a finished leg
};

struct StepInfo {
  uint32_t flags = 0;
  LegMetrics leg;               // valid when flags & kLegDone
  double episode_return = 0.0;  // so far (the whole episode's when it ended)
  int episode_length = 0;       // agent steps so far

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.flags, s.leg, s.episode_return, s.episode_length);
  }
};

// Everything of the task that changes while it runs: copied to save and restore.
struct AirPilotTaskState {
  // Targets, and the drone's per-episode randomisation (drawn at Reset, before any target).
  Rng rng;
  LegTracker leg;
  Eigen::Vector3d error_integral = Eigen::Vector3d::Zero();  // m s, ENU
  double pe_integral = 0.0;                                  // m s, of the scalar PE
  PidGains gains;                                            // the gains in use (gains mode)
  core::EpisodeTally episode;                                // return and agent steps so far
  int leg_index = 0;
  int episode_index = 0;
  double total_energy_j = 0.0;

  // Every member: the task's part of an env's checkpoint (envs/drone_env.h WriteState, through
  // common/binary_io.h Field); list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.rng, s.leg, s.error_integral, s.pe_integral, s.gains, s.episode, s.leg_index,
          s.episode_index, s.total_energy_j);
  }
};

// The range each action component is applied in without clipping, for the env's spec (and so
// for Gymnasium's action_space and PPO's clip before stepping, as SB3 clips to a Box): [-1, 1]
// for gains and velocity with action_squash = clip, the arena for position setpoints, unbounded
// with tanh (every real maps into the range).
void SetActionBounds(const TaskParams& task, core::EnvSpec& spec);

// action -> Drone setpoint; DroneStepResult -> reward, legs, flags; measurement -> observation.
// The env registry's "goto" task: a core::Task on the Drone (envs/core/task.h).
class AirPilotTask {
 public:
  struct Params {
    TaskParams task;
    RewardParams reward;

    Params(const TaskParams& t, const RewardParams& r) : task(t), reward(r) {}
    // From a config with [task] and [reward] (EnvConfig).
    template <typename Config>
    requires requires(const Config& c) {
      c.task.agent_rate_hz;
      c.reward;
    }
    explicit Params(const Config& config) : task(config.task), reward(config.reward) {}
  };
  using State = AirPilotTaskState;
  using Info = StepInfo;
  using Metrics = LegMetrics;  // its metric table: experiments/results/record_fields LegFields
  using Before = double;       // distance_to_target() before the physics steps

  AirPilotTask(const TaskParams& task, const RewardParams& reward);
  explicit AirPilotTask(const Params& params) : AirPilotTask(params.task, params.reward) {}

  int observation_size() const { return TaskParams::ObservationSize(observation_set_); }
  static constexpr int action_size() { return TaskParams::kActionSize; }

  void SetActionBounds(core::EnvSpec& spec) const { airpilot::SetActionBounds(task_, spec); }
  int episode_steps() const { return task_.episode_steps; }

  // Seeds the task's stream (stream 0 of `seed`).
  void Seed(uint64_t seed);
  // Resets `drone` to the start (drawing its randomisation from the task's stream), begins the
  // first leg and writes the first observation.
  void Reset(Drone& drone, float* observation);
  // The action (action_size() values, unbounded) -> the drone's setpoint; kActionClipped /
  // kActionInvalid into `flags`.
  void ApplyAction(const float* action, Drone& drone, uint32_t& flags);
  // The same, starting the step's `info` (its flags cleared first), as core::Task has it.
  void ApplyAction(const float* action, Drone& drone, StepInfo& info) {
    info.flags = 0;
    ApplyAction(action, drone, info.flags);
  }
  Before BeforeStep(const Drone&) const { return distance_to_target(); }
  // After the drone's physics steps, in named stages: the step judged (divergence, crash,
  // arena), the leg's bookkeeping and settle, termination, the finished leg and flags into
  // `info`, the reward, the next leg and the error integral. `info`'s flags already hold
  // ApplyAction's (an invalid action is counted in the leg).
  // `distance_before` is distance_to_target() before the physics steps.
  core::StepResult Evaluate(const Drone& drone, const DroneStepResult& physics,
                            double distance_before, StepInfo& info);
  // A new leg toward `target` from where the drone is now, and its observation.
  void SetTarget(const Eigen::Vector3d& target, const Drone& drone, float* observation);
  void WriteObservation(const disturbances::Measurement& meas, float* observation) const;
  void WriteObservation(const Drone& drone, float* observation) const {
    WriteObservation(drone.measurement(), observation);
  }

  double distance_to_target() const { return state_.leg.distance_to_target(); }
  const Eigen::Vector3d& target() const { return state_.leg.target(); }
  double agent_dt() const { return agent_dt_; }
  const AirPilotTaskState& state() const { return state_; }
  void set_state(const AirPilotTaskState& state) { state_ = state; }
  // The state by its field list (the TASK part of an env's checkpoint).
  void WriteState(BinaryWriter& out) const { out.Field(state_); }
  void ReadState(BinaryReader& in) { in.Field(state_, "env task state"); }

 private:
  // What a physics step did, judged once from the drone: the termination conditions that every
  // later stage of Evaluate (leg, termination, reward, flags) reads.
  struct StepOutcome {
    bool diverged = false;       // the physics went non-finite: nothing else is judged
    bool crashed = false;        // contact, or tilt past crash_tilt
    bool out_of_bounds = false;  // left the arena
    uint32_t Flags() const;      // kDiverged, kCrashed, kOutOfBounds
  };

  // Evaluate's stages, in the order it runs them.
  StepOutcome JudgeStep(const Drone& drone, const DroneStepResult& physics) const;
  bool UpdateLeg(const Drone& drone, const DroneStepResult& physics, const StepOutcome& outcome,
                 uint32_t action_flags);
  core::StepResult EndOfEpisode(const StepOutcome& outcome) const;
  void ReportFinishedLeg(bool settled, const StepOutcome& outcome, const core::StepResult& end,
                         StepInfo& info) const;
  double StepReward(const DroneStepResult& physics, const StepOutcome& outcome,
                    double distance_before, bool settled, const StepInfo& info) const;
  bool StartNextLeg(const Drone& drone);

  void StartLeg(const Eigen::Vector3d& start, const Eigen::Vector3d& target);
  Eigen::Vector3d DrawTarget(const Eigen::Vector3d& from);
  void UpdateErrorIntegral(const Eigen::Vector3d& measured_position);
  bool OutsideArena(const Eigen::Vector3d& p) const;

  TaskParams task_;
  RewardParams reward_;
  // The config's mode strings, parsed once.
  ObservationSet observation_set_;
  ActionMode action_mode_;
  RewardVariant reward_variant_;
  bool use_tanh_ = false;
  VelocityNorm velocity_norm_ = VelocityNorm::kVector;
  double agent_dt_ = 0.04;
  AirPilotTaskState state_;
};

static_assert(core::Task<AirPilotTask, Drone, DroneStepResult>);

}  // namespace airpilot
