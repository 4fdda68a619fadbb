// Task: the job an env sets its plant (the drone), apart from the plant itself: action ->
// the plant's setpoint -> (the plant's own step) -> judged: reward, terminated / truncated, the
// task's metrics into its Info -> the next observation. An env generic over its task
// (envs/drone_env.h: DroneTaskEnv<T>) owns the plant, the spec and the checkpoint; the task owns
// only its own state (targets, integrals, legs, its RNG stream) and saves and loads it itself.
// A concept rather than a base class, as Env is: every call per env and step is direct.
//
// Adding a task: its own files (a class satisfying Task<T, Drone, DroneStepResult>, its params, its
// metric record) and one line in the env registry (experiments/config/env_registry.cc), which the
// CLI, training, sweeps, the results writer, the report and Python read.
#pragma once

#include <concepts>
#include <cstdint>

#include "common/binary_io.h"
#include "envs/core/env.h"

namespace airpilot::core {

// What an env generic over T asks of T, on a plant of type Plant whose step reports a Physics
// (the physics of one agent step: energy, tilt, contact, divergence; the drone's is
// DroneStepResult).
//
//   typename T::Params   what T is built from: T(const Params&) (validated by the config layer)
//   typename T::State    everything of T that changes while it runs: copied to save / restore
//   typename T::Info     what one step reports besides the reward (flags, a finished leg's
//                        metrics, the episode so far); the env's Info; read before auto-reset
//   typename T::Metrics  the record of one finished unit of the task (a leg, an episode): the
//                        row type of the task's own metric table (experiments/results)
//   typename T::Before   what Evaluate needs from before the plant's step (e.g. the distance)
//
//   ct.observation_size()      floats per observation (the config's observation set)
//   T::action_size()           floats per action
//   ct.SetActionBounds(spec)   the action bounds of the env's spec (Gymnasium's action_space)
//   ct.episode_steps()         agent steps after which an episode is truncated (0: none)
//   t.Seed(seed)               seeds T's own stream(s) from the env's seed
//   t.Reset(plant, obs)        resets the plant to T's start and writes the first observation
//   t.ApplyAction(a, plant, info)   action -> the plant's setpoint; starts the step's `info`
//                                    (its flags: clipped, invalid)
//   ct.BeforeStep(cplant)      -> Before, just before the plant steps
//   t.Evaluate(cplant, physics, before, info) -> StepResult: reward, terminated apart from
//                              truncated, metrics and flags into `info`, the next leg if any
//   ct.WriteObservation(cplant, obs)   the observation after the step
//   ct.state() / t.set_state(s)        the state as data (EnvSnapshot, replay)
//   ct.WriteState(out) / t.ReadState(in)   the state through a checkpoint's binary stream;
//                              ReadState throws std::runtime_error on a stream of another shape
// T::Info must have a Fields list (common/binary_io.h), since a checkpoint holds it too.
template <typename T, typename Plant, typename Physics>
concept Task = requires(T t, const T ct, Plant& plant, const Plant& cplant, const Physics& physics,
                        const typename T::Before& before, const typename T::State& state,
                        typename T::Info& info, EnvSpec& spec, const float* action,
                        float* observation, uint64_t seed, BinaryWriter& out, BinaryReader& in) {
  typename T::Params;
  typename T::Metrics;
  requires std::constructible_from<T, const typename T::Params&>;
  { ct.observation_size() } -> std::convertible_to<int>;
  { T::action_size() } -> std::convertible_to<int>;
  ct.SetActionBounds(spec);
  { ct.episode_steps() } -> std::convertible_to<int>;
  t.Seed(seed);
  t.Reset(plant, observation);
  t.ApplyAction(action, plant, info);
  { ct.BeforeStep(cplant) } -> std::same_as<typename T::Before>;
  { t.Evaluate(cplant, physics, before, info) } -> std::same_as<StepResult>;
  ct.WriteObservation(cplant, observation);
  { ct.state() } -> std::convertible_to<const typename T::State&>;
  t.set_state(state);
  ct.WriteState(out);
  t.ReadState(in);
};

}  // namespace airpilot::core
