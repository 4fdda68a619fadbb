#include "envs/airpilot_task.h"

#include <algorithm>
#include <cmath>

#include "envs/task_agent_io.h"

namespace airpilot {

AirPilotTask::AirPilotTask(const TaskParams& task, const RewardParams& reward)
    : task_(task),
      reward_(reward),
      observation_set_(task.ObservationSetKind()),
      action_mode_(task.ActionModeKind()),
      reward_variant_(reward.VariantKind()),
      use_tanh_(task.ActionSquashKind() == ActionSquash::kTanh),
      velocity_norm_(task.VelocityNormKind()),
      agent_dt_(1.0 / task.agent_rate_hz) {
  state_.leg.Configure(task_.settle_steps, task_.tolerance, agent_dt_);
}

void AirPilotTask::Seed(uint64_t seed) { state_.rng.Seed(seed, 0); }

void AirPilotTask::Reset(Drone& drone, float* observation) {
  drone.Reset(Eigen::Vector3d(task_.start.data()), state_.rng);
  state_.gains = {};
  state_.episode = {};
  state_.leg_index = 0;
  state_.total_energy_j = 0.0;
  ++state_.episode_index;
  StartLeg(drone.position(), Eigen::Vector3d(task_.first_target.data()));
  WriteObservation(drone.measurement(), observation);
}

void AirPilotTask::StartLeg(const Eigen::Vector3d& start, const Eigen::Vector3d& target) {
  state_.leg.Begin(state_.leg_index, start, target);
  state_.error_integral.setZero();
  state_.pe_integral = 0.0;
}

Eigen::Vector3d AirPilotTask::DrawTarget(const Eigen::Vector3d& from) {
  // Rejection sampling keeps targets uniform in the box; a bounded number of tries keeps the
  // step time bounded when the box is nearly inside the minimum distance.
  Eigen::Vector3d target;
  for (int attempt = 0; attempt < 64; ++attempt) {
    for (int i = 0; i < 3; ++i) {
      target[i] = state_.rng.Uniform(task_.target_box_min[i], task_.target_box_max[i]);
    }
    if ((target - from).norm() >= task_.min_target_distance) break;
  }
  return target;
}

void AirPilotTask::ApplyAction(const float* action, Drone& drone, uint32_t& flags) {
  const TaskModes modes{observation_set_, action_mode_, use_tanh_, velocity_norm_};
  const TaskSetpoint sp = TaskActionSetpoint(task_, modes, action, drone.measurement(), target(),
                                             state_.error_integral, state_.gains, flags);
  if (sp.position) {
    drone.SetPositionSetpoint(sp.value, sp.yaw);
  } else {
    drone.SetVelocitySetpoint(sp.value, sp.yaw);
  }
}

void SetActionBounds(const TaskParams& task, core::EnvSpec& spec) {
  for (int i = 0; i < TaskParams::kActionSize; ++i) {
    if (task.ActionModeKind() == ActionMode::kPosition) {
      spec.action_low[i] = static_cast<float>(task.arena_min[i]);
      spec.action_high[i] = static_cast<float>(task.arena_max[i]);
    } else if (task.ActionModeKind() != ActionMode::kVelocityMps &&
               task.ActionSquashKind() == ActionSquash::kClip) {
      spec.action_low[i] = -1.0f;
      spec.action_high[i] = 1.0f;
    }
  }
}

bool AirPilotTask::OutsideArena(const Eigen::Vector3d& p) const {
  for (int i = 0; i < 3; ++i) {
    if (p[i] < task_.arena_min[i] || p[i] > task_.arena_max[i]) return true;
  }
  return false;
}

core::StepResult AirPilotTask::Evaluate(const Drone& drone, const DroneStepResult& physics,
                                        double distance_before, StepInfo& info) {
  state_.total_energy_j += physics.energy_j;
  const StepOutcome outcome = JudgeStep(drone, physics);
  const bool settled = UpdateLeg(drone, physics, outcome, info.flags);
  core::StepResult result = EndOfEpisode(outcome);
  ReportFinishedLeg(settled, outcome, result, info);
  info.flags |= outcome.Flags();
  // Before the next leg begins: the reward reads the distances of the leg this step flew.
  result.reward = StepReward(physics, outcome, distance_before, settled, info);
  state_.episode.Add(result.reward);
  info.episode_return = state_.episode.episode_return;
  info.episode_length = static_cast<int>(state_.episode.length);
  const bool new_leg = settled && StartNextLeg(drone);
  // A new leg starts with a zero integral, and a diverged step has no position to integrate.
  if (!new_leg && !outcome.diverged) UpdateErrorIntegral(drone.measurement().position);
  return result;
}

uint32_t AirPilotTask::StepOutcome::Flags() const {
  return (crashed ? kCrashed : 0u) | (out_of_bounds ? kOutOfBounds : 0u) |
         (diverged ? kDiverged : 0u);
}

AirPilotTask::StepOutcome AirPilotTask::JudgeStep(const Drone& drone,
                                                  const DroneStepResult& physics) const {
  // A diverged state is no position or attitude: it is neither a crash nor a flight out of the
  // arena, only a truncation.
  StepOutcome outcome;
  outcome.diverged = physics.diverged;
  if (outcome.diverged) return outcome;
  const bool touched = physics.contact_geom >= 0;
  outcome.crashed = touched || drone.tilt_deg() > task_.crash_tilt;
  outcome.out_of_bounds = OutsideArena(drone.position());
  return outcome;
}

// The leg's bookkeeping for the step: an invalid action is counted in the leg that flew it, and
// a diverged step ends the leg (reported, never silently dropped). True on the step it settles.
bool AirPilotTask::UpdateLeg(const Drone& drone, const DroneStepResult& physics,
                             const StepOutcome& outcome, uint32_t action_flags) {
  if (action_flags & kActionInvalid) state_.leg.CountInvalidAction();
  if (outcome.diverged) {
    state_.leg.Diverge();
    return false;
  }
  return state_.leg.Update(drone.position(), physics.max_tilt_deg, physics.energy_j);
}

// Crashes and leaving the arena are the task's failures (terminated: no bootstrap); divergence
// and the step limit only cut the episode short (truncated: bootstrap from the final observation).
core::StepResult AirPilotTask::EndOfEpisode(const StepOutcome& outcome) const {
  core::StepResult result;
  result.terminated = outcome.crashed || outcome.out_of_bounds;
  result.truncated =
      !result.terminated && (outcome.diverged || state_.episode.length + 1 >= task_.episode_steps);
  return result;
}

// A leg ends when it settles, or unsettled when the episode ends on it: either way its metrics
// go into `info` once (a leg that settled earlier and is still being flown is not reported twice).
void AirPilotTask::ReportFinishedLeg(bool settled, const StepOutcome& outcome,
                                     const core::StepResult& end, StepInfo& info) const {
  if (settled) {
    info.flags |= kSettled | kLegDone;
    info.leg = state_.leg.MetricsSoFar(false);
  } else if ((end.terminated || end.truncated) && state_.leg.steps() > 0 &&
             !(state_.leg.MetricsSoFar(false).settled)) {
    info.flags |= kLegDone;
    info.leg = state_.leg.MetricsSoFar(outcome.crashed);
  }
}

// The reward variant on this step's summary; zero for a diverged step, whose numbers are no
// flight.
double AirPilotTask::StepReward(const DroneStepResult& physics, const StepOutcome& outcome,
                                double distance_before, bool settled, const StepInfo& info) const {
  if (outcome.diverged) return 0.0;
  StepSummary summary;
  summary.distance_before = distance_before;
  summary.distance_after = state_.leg.distance_to_target();
  summary.settled = settled;
  if (settled) summary.effective_speed = info.leg.effective_speed_mps;
  summary.max_tilt_deg = physics.max_tilt_deg;
  summary.energy_j = physics.energy_j;
  summary.dt = agent_dt_;
  summary.crashed = outcome.crashed;
  return ComputeReward(reward_, reward_variant_, summary);
}

// After a settled leg: with random targets the next leg starts here, toward a fresh target;
// without, the drone keeps holding the settled one (an evaluation sets the next by SetTarget).
// True when a leg began.
bool AirPilotTask::StartNextLeg(const Drone& drone) {
  if (!task_.random_targets) return false;
  ++state_.leg_index;
  const Eigen::Vector3d from = drone.position();
  StartLeg(from, DrawTarget(from));
  return true;
}

void AirPilotTask::SetTarget(const Eigen::Vector3d& target, const Drone& drone,
                             float* observation) {
  ++state_.leg_index;
  StartLeg(drone.position(), target);
  WriteObservation(drone.measurement(), observation);
}

void AirPilotTask::UpdateErrorIntegral(const Eigen::Vector3d& measured_position) {
  IntegrateTaskError(target(), measured_position, agent_dt_, task_.integral_limit,
                     state_.error_integral, state_.pe_integral);
}

void AirPilotTask::WriteObservation(const disturbances::Measurement& meas,
                                    float* observation) const {
  WriteTaskObservation(observation_set_, target(), meas, state_.error_integral, state_.pe_integral,
                       observation);
}

}  // namespace airpilot
