#include "experiments/run/evaluation.h"

#include <limits>

#include "experiments/run/flight.h"

namespace airpilot {

Eigen::Vector3d EvaluationTarget(const TaskParams& task, uint64_t seed, int k) {
  // Its own stream per (seed, k): the k-th target does not depend on how many came before.
  Rng rng(seed, 1000003ULL + static_cast<uint64_t>(k));
  const Eigen::Vector3d start(task.start.data());
  Eigen::Vector3d t;
  for (int attempt = 0; attempt < 64; ++attempt) {
    for (int i = 0; i < 3; ++i) t[i] = rng.Uniform(task.target_box_min[i], task.target_box_max[i]);
    if ((t - start).norm() >= task.min_target_distance) break;
  }
  return t;
}

EvaluationResult Evaluate(
    std::shared_ptr<const QuadrotorModel> model, EnvConfig config,
    const std::function<std::unique_ptr<agents::Controller>()>& make_controller, int episodes,
    uint64_t seed, const std::optional<Eigen::Vector3d>& target,
    const std::function<void(int, const DroneEnv&)>& on_step) {
  config.task.random_targets = false;
  EvaluationResult result;
  for (int k = 0; k < episodes; ++k) {
    const Eigen::Vector3d t = target ? *target : EvaluationTarget(config.task, seed, k);
    for (int i = 0; i < 3; ++i) config.task.first_target[i] = t[i];
    DroneEnv env(model, config, seed + static_cast<uint64_t>(k));
    std::unique_ptr<agents::Controller> controller = make_controller();
    StepObserver observe;
    if (on_step) observe = [&, k](const DroneEnv& e) { on_step(k, e); };
    const FlightResult flight = FlyEpisode(env, *controller, /*stop_at_first_leg=*/true, observe);
    if (!flight.legs.empty()) result.legs.push_back(flight.legs.front());
    result.returns.push_back(flight.episode_return);
  }
  result.summary = Summarise(result.legs, result.returns);
  return result;
}

EvaluationSummary Summarise(const std::vector<LegMetrics>& legs,
                            const std::vector<double>& returns) {
  EvaluationSummary s;
  s.legs = static_cast<int>(legs.size());
  int settled = 0, finite = 0;
  double settling = 0.0;
  for (const LegMetrics& l : legs) {
    // A diverged leg has no navigation error (NaN): it counts in diverged_rate instead of
    // pulling the mean to NaN or, worse, to a made-up distance.
    if (!l.diverged) {
      s.nav_error_m += l.nav_error_m;
      ++finite;
    }
    s.effective_speed_mps += l.effective_speed_mps;
    s.overshoot_m += l.overshoot_m;
    s.energy_j += l.energy_j;
    s.max_tilt_deg += l.max_tilt_deg;
    s.crash_rate += l.crashed ? 1.0 : 0.0;
    s.diverged_rate += l.diverged ? 1.0 : 0.0;
    s.invalid_action_rate += l.invalid_actions > 0 ? 1.0 : 0.0;
    if (l.settled) {
      ++settled;
      settling += l.settling_time_s;
    }
  }
  if (s.legs > 0) {
    const double n = s.legs;
    s.effective_speed_mps /= n;
    s.overshoot_m /= n;
    s.energy_j /= n;
    s.max_tilt_deg /= n;
    s.crash_rate /= n;
    s.diverged_rate /= n;
    s.invalid_action_rate /= n;
    s.success_rate = settled / n;
  }
  s.nav_error_m = finite > 0 ? s.nav_error_m / finite : std::numeric_limits<double>::quiet_NaN();
  s.settling_time_s = settled > 0 ? settling / settled : std::numeric_limits<double>::infinity();
  for (double r : returns) s.mean_return += r;
  if (!returns.empty()) s.mean_return /= static_cast<double>(returns.size());
  return s;
}

}  // namespace airpilot
