#include "envs/track/track_task.h"

#include <cmath>

namespace airpilot {

TrackTask::TrackTask(const TaskParams& task, const RewardParams& reward, const TrackParams& track)
    : task_(task),
      reward_(reward),
      track_(track),
      path_(track.Path()),
      modes_(TaskModes::Of(task)),
      reward_variant_(track.RewardKind()),
      agent_dt_(1.0 / task.agent_rate_hz),
      episode_steps_(track.EpisodeSteps(task.agent_rate_hz)) {
  state_.tracker.Configure(track.period, track.on_track_tolerance);
}

void TrackTask::Seed(uint64_t seed) { state_.rng.Seed(seed, 0); }

void TrackTask::Reset(Drone& drone, float* observation) {
  state_.step = 0;
  drone.Reset(path_.At(0.0).position, state_.rng);
  state_.tracker.Begin();
  state_.error_integral.setZero();
  state_.pe_integral = 0.0;
  state_.gains = {};
  state_.episode = {};
  state_.total_energy_j = 0.0;
  ++state_.episode_index;
  WriteObservation(drone.measurement(), observation);
}

disturbances::Measurement TrackTask::RelativeMeasurement(
    const disturbances::Measurement& meas) const {
  disturbances::Measurement relative = meas;
  relative.velocity -= reference().velocity;
  return relative;
}

void TrackTask::ApplyAction(const float* action, Drone& drone, uint32_t& flags) {
  const ReferencePoint ref = reference();
  const TaskSetpoint sp =
      TaskActionSetpoint(task_, modes_, action, RelativeMeasurement(drone.measurement()),
                         ref.position, state_.error_integral, state_.gains, flags);
  if (sp.position) {
    if (track_.feed_forward) {
      drone.SetPositionSetpoint(sp.value, ref.velocity, sp.yaw);
    } else {
      drone.SetPositionSetpoint(sp.value, sp.yaw);
    }
  } else {
    drone.SetVelocitySetpoint(
        track_.feed_forward ? Eigen::Vector3d(sp.value + ref.velocity) : sp.value, sp.yaw);
  }
}

core::StepResult TrackTask::Evaluate(const Drone& drone, const DroneStepResult& physics,
                                     TrackStepInfo& info) {
  state_.total_energy_j += physics.energy_j;
  const Eigen::Vector3d ref_before = reference().position;
  ++state_.step;
  const double t = time();
  // A diverged state is no position or attitude: neither a crash nor a flight out of the arena.
  const bool diverged = physics.diverged;
  bool crashed = false, out_of_bounds = false;
  if (!diverged) {
    crashed = physics.contact_geom >= 0 || drone.tilt_deg() > task_.crash_tilt;
    const Eigen::Vector3d p = drone.position();
    for (int i = 0; i < 3; ++i) {
      if (p[i] < task_.arena_min[i] || p[i] > task_.arena_max[i]) out_of_bounds = true;
    }
  }
  if (info.flags & kActionInvalid) state_.tracker.CountInvalidAction();
  TrackStepEvent event;
  const ReferencePoint ref = reference();
  double error = 0.0;
  if (diverged) {
    state_.tracker.Diverge(t);
  } else {
    error = (drone.position() - ref.position).norm();
    event = state_.tracker.Update(t, error, (ref.position - ref_before).norm(),
                                  physics.max_tilt_deg, physics.energy_j);
  }
  // Crashes and leaving the arena are failures (terminated: no bootstrap); divergence and the
  // end of the laps only cut the episode short (truncated).
  core::StepResult result;
  result.terminated = crashed || out_of_bounds;
  result.truncated = !result.terminated && (diverged || state_.step >= episode_steps_);
  info.lap_done = event.lap_done;
  if (result.terminated || result.truncated) {
    info.flags |= kLegDone;
    info.metrics = state_.tracker.MetricsSoFar(crashed);
  }
  info.flags |=
      (crashed ? kCrashed : 0u) | (out_of_bounds ? kOutOfBounds : 0u) | (diverged ? kDiverged : 0u);
  if (!diverged) {
    TrackStepSummary summary;
    summary.error_m = error;
    summary.dt = agent_dt_;
    summary.lap_done = event.lap_done;
    summary.lap_speed_mps = event.lap_speed_mps;
    summary.max_tilt_deg = physics.max_tilt_deg;
    summary.crashed = crashed;
    result.reward = ComputeTrackReward(reward_, track_, reward_variant_, summary);
  }
  state_.episode.Add(result.reward);
  info.episode_return = state_.episode.episode_return;
  info.episode_length = static_cast<int>(state_.episode.length);
  if (!diverged) {
    IntegrateTaskError(ref.position, drone.measurement().position, agent_dt_, task_.integral_limit,
                       state_.error_integral, state_.pe_integral);
  }
  return result;
}

void TrackTask::WriteObservation(const disturbances::Measurement& meas, float* observation) const {
  WriteTaskObservation(modes_.observation, reference().position, RelativeMeasurement(meas),
                       state_.error_integral, state_.pe_integral, observation);
}

}  // namespace airpilot
