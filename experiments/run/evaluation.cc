#include "experiments/run/evaluation.h"

#include <algorithm>
#include <limits>
#include <vector>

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

namespace {

// Episodes flown together by EvaluateTogether: at most this many envs (and their MuJoCo data)
// alive at once.
constexpr int kEpisodesTogether = 64;

// Episode k's env: one leg to `target` or the k-th evaluation target, seeded seed + k.
std::unique_ptr<DroneEnv> EpisodeEnv(const std::shared_ptr<const QuadrotorModel>& model,
                                     EnvConfig config, uint64_t seed, int k,
                                     const std::optional<Eigen::Vector3d>& target) {
  config.task.random_targets = false;
  const Eigen::Vector3d t = target ? *target : EvaluationTarget(config.task, seed, k);
  for (int i = 0; i < 3; ++i) config.task.first_target[i] = t[i];
  return std::make_unique<DroneEnv>(model, config, seed + static_cast<uint64_t>(k));
}

void File(const FlightResult& flight, EvaluationResult& result) {
  if (!flight.legs.empty()) result.legs.push_back(flight.legs.front());
  result.returns.push_back(flight.episode_return);
}

}  // namespace

EvaluationResult Evaluate(
    std::shared_ptr<const QuadrotorModel> model, EnvConfig config,
    const std::function<std::unique_ptr<agents::Controller>()>& make_controller, int episodes,
    uint64_t seed, const std::optional<Eigen::Vector3d>& target,
    const std::function<void(int, const DroneEnv&)>& on_step) {
  EvaluationResult result;
  for (int k = 0; k < episodes; ++k) {
    const std::unique_ptr<DroneEnv> episode = EpisodeEnv(model, config, seed, k, target);
    DroneEnv& env = *episode;
    std::unique_ptr<agents::Controller> controller = make_controller();
    StepObserver observe;
    if (on_step) observe = [&, k](const DroneEnv& e) { on_step(k, e); };
    File(FlyEpisode(env, *controller, /*stop_at_first_leg=*/true, observe), result);
  }
  result.summary = Summarise(result.legs, result.returns);
  return result;
}

EvaluationResult EvaluateTogether(std::shared_ptr<const QuadrotorModel> model, EnvConfig config,
                                  const BatchPolicyFunction& policy, int episodes, uint64_t seed,
                                  const std::optional<Eigen::Vector3d>& target,
                                  const std::function<void(int, const DroneEnv&)>& on_step) {
  constexpr int kAction = DroneEnv::action_size();
  EvaluationResult result;
  for (int first = 0; first < episodes; first += kEpisodesTogether) {
    const int n = std::min(kEpisodesTogether, episodes - first);
    std::vector<std::unique_ptr<DroneEnv>> envs;
    for (int i = 0; i < n; ++i) envs.push_back(EpisodeEnv(model, config, seed, first + i, target));
    const int obs_size = envs.front()->observation_size();
    std::vector<float> obs(static_cast<size_t>(n) * obs_size);
    for (int i = 0; i < n; ++i) envs[i]->Reset(&obs[static_cast<size_t>(i) * obs_size]);
    std::vector<FlightResult> flights(n);
    std::vector<int> flying(n);  // the episodes (of this group) not yet over, in order
    for (int i = 0; i < n; ++i) flying[i] = i;
    std::vector<float> rows(obs.size()), actions(static_cast<size_t>(n) * kAction);
    while (!flying.empty()) {
      const int m = static_cast<int>(flying.size());
      for (int j = 0; j < m; ++j) {
        std::copy_n(&obs[static_cast<size_t>(flying[j]) * obs_size], obs_size,
                    &rows[static_cast<size_t>(j) * obs_size]);
      }
      policy(rows.data(), m, actions.data());
      for (int j0 = 0; j0 < m; j0 += DroneEnv::kStepsTogether) {
        const int count = std::min<int>(DroneEnv::kStepsTogether, m - j0);
        DroneEnv* group[DroneEnv::kStepsTogether];
        const float* group_actions[DroneEnv::kStepsTogether];
        float* group_obs[DroneEnv::kStepsTogether];
        StepResult results[DroneEnv::kStepsTogether];
        for (int j = 0; j < count; ++j) {
          const int i = flying[j0 + j];
          group[j] = envs[i].get();
          group_actions[j] = &actions[static_cast<size_t>(j0 + j) * kAction];
          group_obs[j] = &obs[static_cast<size_t>(i) * obs_size];
        }
        DroneEnv::StepTogether(group, group_actions, group_obs, results, count);
        for (int j = 0; j < count; ++j) {
          const int i = flying[j0 + j];
          if (on_step) on_step(first + i, *envs[i]);
          if (FileStep(*envs[i], results[j], /*stop_at_first_leg=*/true, flights[i])) {
            flying[j0 + j] = -1;  // over: dropped below, after this step
          }
        }
      }
      flying.erase(std::remove(flying.begin(), flying.end(), -1), flying.end());
    }
    for (const FlightResult& flight : flights) File(flight, result);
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
