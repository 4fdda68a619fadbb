#include "experiments/config/env_registry.h"

#include <stdexcept>

#include "envs/drone_vec_env.h"
#include "envs/pendulum/pendulum_env.h"
#include "experiments/config/env_setup.h"
#include "experiments/config/track_env_entry.h"

namespace airpilot {

void EnvRegistry::Add(EnvEntry entry) {
  if (!entry.vec_env_options || !entry.spec || !entry.make_vec_env) {
    throw std::logic_error("EnvRegistry::Add: " + entry.name +
                           " lacks vec_env_options, spec or make_vec_env");
  }
  std::vector<std::string> names = entry.aliases;
  names.push_back(entry.name);
  for (const std::string& n : names) {
    if (n.empty() || Find(n)) throw std::logic_error("EnvRegistry::Add: name \"" + n + "\" taken");
  }
  entries_.push_back(std::move(entry));
}

const EnvEntry* EnvRegistry::Find(std::string_view name) const {
  for (const EnvEntry& e : entries_) {
    if (e.name == name) return &e;
    for (const std::string& alias : e.aliases) {
      if (alias == name) return &e;
    }
  }
  return nullptr;
}

std::string EnvRegistry::UnknownMessage(std::string_view name) const {
  std::string known;
  for (const std::string& n : Names()) known += (known.empty() ? "" : ", ") + n;
  return "unknown task \"" + std::string(name) + "\"; known: " + known;
}

std::vector<std::string> EnvRegistry::Names() const {
  std::vector<std::string> names;
  for (const EnvEntry& e : entries_) names.push_back(e.name);
  return names;
}

namespace {

// The AirPilot point-to-point task on the drone: [task], [reward] and the drone's sections.
EnvEntry GotoEntry() {
  EnvEntry e;
  e.name = "goto";
  e.aliases = {"clover"};
  e.doc = "the AirPilot point-to-point task: fly legs to seeded targets (the paper's)";
  e.drone = true;
  e.vec_env_options = [](const RunConfig& c) { return VecEnvOptionsOf(c.env.vec_env); };
  e.vec_env_keys = {"vec_env.num_envs", "vec_env.threads", "vec_env.seed"};
  e.spec = [](const RunConfig& c) {
    core::EnvSpec spec = core::EnvSpec::Unbounded(
        c.env.task.ObservationSize(), TaskParams::kActionSize, c.env.task.episode_steps);
    SetActionBounds(c.env.task, spec);
    return spec;
  };
  e.make_vec_env = [](const RunConfig& c, std::shared_ptr<const QuadrotorModel> model,
                      const core::VecEnvOptions& o) -> std::unique_ptr<core::VectorEnv> {
    EnvConfig env = c.env;
    env.vec_env.num_envs = o.num_envs;
    env.vec_env.threads = o.threads;
    env.vec_env.seed = static_cast<int>(o.seed);
    return std::make_unique<DroneVecEnv>(std::move(model), env);
  };
  e.evaluation = EvaluationKind::kLegs;
  // Every EvaluationSummary member (docs/metrics.md).
  e.metrics = {"legs",
               "success_rate",
               "nav_error_m",
               "effective_speed_mps",
               "settling_time_s",
               "overshoot_m",
               "energy_j",
               "max_tilt_deg",
               "crash_rate",
               "diverged_rate",
               "invalid_action_rate",
               "mean_return"};
  return e;
}

// Gymnasium's Pendulum-v1: [pendulum].
EnvEntry PendulumEntry() {
  EnvEntry e;
  e.name = "pendulum";
  e.doc = "Gymnasium's Pendulum-v1 swing-up (a check of the learners)";
  e.drone = false;
  e.vec_env_options = [](const RunConfig& c) {
    return core::VecEnvOptions{c.pendulum.num_envs, 1, static_cast<uint64_t>(c.pendulum.seed)};
  };
  e.vec_env_keys = {"pendulum.num_envs", "", "pendulum.seed"};
  e.spec = [](const RunConfig& c) { return pendulum::PendulumEnv(c.pendulum, 0).spec(); };
  e.make_vec_env = [](const RunConfig& c, std::shared_ptr<const QuadrotorModel>,
                      const core::VecEnvOptions& o) -> std::unique_ptr<core::VectorEnv> {
    pendulum::PendulumParams p = c.pendulum;
    p.num_envs = o.num_envs;
    p.seed = static_cast<int>(o.seed);
    return std::make_unique<pendulum::PendulumVecEnv>(p);
  };
  e.evaluation = EvaluationKind::kEpisodeReturns;
  e.metrics = {"mean_return"};
  return e;
}

}  // namespace

const EnvRegistry& BuiltinEnvs() {
  static const EnvRegistry registry = [] {
    EnvRegistry r;
    // One line per env.
    r.Add(GotoEntry());
    r.Add(PendulumEntry());
    r.Add(TrackEnvEntry());
    return r;
  }();
  return registry;
}

}  // namespace airpilot
