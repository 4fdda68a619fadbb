#include "experiments/run/bench.h"

#include <algorithm>
#include <chrono>
#include <functional>

#include "envs/core/thread_pool.h"
#include "envs/drone_vec_env.h"
#include "envs/step_state.h"
#include "experiments/config/env_setup.h"
#include "experiments/run/env_memory.h"

namespace airpilot {
namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Bare mj_step as mujoco-testspeed runs it: one mjData per thread, nothing else in the loop.
// Its states come from the env (BenchReference::kFlight: each run of `segment` steps starts from
// one of the env's current states, a copy of a few dozen numbers, inside the timing, about 0.02 %
// of it) or from the hover keyframe turned to a flying attitude (kHover).
class RawStepper {
 public:
  RawStepper(const QuadrotorModel& model, int threads, std::vector<const mjData*> flight,
             int segment)
      : model_(model), pool_(threads), flight_(std::move(flight)), segment_(std::max(1, segment)) {
    for (int t = 0; t < threads; ++t) {
      data_.push_back(mj_makeData(model.model()));
      ResetToHover(data_.back());
    }
    step_ = [this](int t) {
      mjData* d = data_[t];
      if (flight_.empty()) {
        for (int i = 0; i < kSliceSteps; ++i) mj_step(model_.model(), d);
        // Back to the start: a drone that drifted to the floor would add contacts.
        ResetToHover(d);
        return;
      }
      const size_t n = flight_.size();
      for (int i = 0, k = t; i < kSliceSteps; i += segment_, k += static_cast<int>(data_.size())) {
        CopyReferenceState(model_.model(), flight_[k % n], d);
        for (int j = 0; j < segment_; ++j) mj_step(model_.model(), d);
      }
    };
  }
  ~RawStepper() {
    for (mjData* d : data_) mj_deleteData(d);
  }
  long Slice() {  // physics steps taken, all threads together
    pool_.ParallelFor(static_cast<int>(data_.size()), step_);
    return static_cast<long>(kSliceSteps) * data_.size();
  }

 private:
  void ResetToHover(mjData* d) const {
    mj_resetDataKeyframe(model_.model(), d, model_.ids().hover_key);
    const Eigen::Quaterniond q = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d::UnitX());
    mjtNum* qpos = d->qpos + model_.ids().qpos_adr + 3;
    qpos[0] = q.w(), qpos[1] = q.x(), qpos[2] = q.y(), qpos[3] = q.z();
  }
  static constexpr int kSliceSteps = 4000;
  const QuadrotorModel& model_;
  core::ThreadPool pool_;
  std::vector<mjData*> data_;
  const std::vector<const mjData*> flight_;  // the env's drones (kFlight), or none
  const int segment_;
  std::function<void(int)> step_;
};

// A VecEnv flying to the paper's target with mid-range gains: settles, truncations and resets
// included, as in training.
class EnvStepper {
 public:
  EnvStepper(std::shared_ptr<const QuadrotorModel> model, EnvConfig config, int threads, int envs)
      : vec_(model, [&] {
          config.vec_env.num_envs = envs;
          config.vec_env.threads = threads;
          return config;
        }()) {
    vec_.Reset();
    actions_ = BatchMatrix::Zero(envs, vec_.action_size());
    if (config.task.ActionModeKind() == ActionMode::kPosition) {
      for (int i = 0; i < envs; ++i) {
        for (int k = 0; k < 3; ++k)
          actions_(i, k) = static_cast<float>(config.task.first_target[k]);
      }
    }
    // About as many physics steps per slice as the raw stepper takes.
    steps_per_slice_ =
        std::max(1, 4000 * threads / (envs * vec_.env(0).physics_steps_per_agent_step()));
  }
  std::vector<const mjData*> FlightStates() const {
    std::vector<const mjData*> states;
    for (int i = 0; i < vec_.num_envs(); ++i) states.push_back(vec_.env(i).drone().data());
    return states;
  }
  long Slice() {  // env (agent) steps taken
    for (int k = 0; k < steps_per_slice_; ++k) vec_.Step(actions_);
    return static_cast<long>(steps_per_slice_) * vec_.num_envs();
  }

 private:
  DroneVecEnv vec_;
  BatchMatrix actions_;
  int steps_per_slice_ = 1;
};

}  // namespace

void CopyReferenceState(const mjModel* m, const mjData* from, mjData* to) {
  CopyStepState(m, from, to);
  // Held, not state: the env's drones rewrite them before every mj_step2, bare mj_step reuses them.
  std::copy_n(from->qfrc_applied, m->nv, to->qfrc_applied);
  std::copy_n(from->xfrc_applied, 6 * m->nbody, to->xfrc_applied);
}

std::vector<BenchResult> RunBench(const EnvConfig& config, const BenchOptions& options) {
  std::shared_ptr<const QuadrotorModel> model = LoadModel(config);
  CheckVecEnvMemory(*model, config, options.envs);
  const int per_agent_step =
      static_cast<int>(std::lround(model->physics_rate_hz() / config.task.agent_rate_hz));
  std::vector<BenchResult> results;
  for (int threads = 1; threads <= options.max_threads; ++threads) {
    const Clock::time_point setup = Clock::now();
    EnvStepper env(model, config, threads, options.envs);
    RawStepper raw(*model, threads,
                   options.reference == BenchReference::kFlight ? env.FlightStates()
                                                                : std::vector<const mjData*>{},
                   per_agent_step);
    raw.Slice();  // warm both up
    env.Slice();
    const double setup_s = Seconds(setup);
    std::vector<double> raw_rates, env_rates;
    for (int r = 0; r < options.repeats; ++r) {
      // Slices of ~10 ms, alternated, so that the VM's changes of speed state hit both alike.
      long raw_steps = 0, env_steps = 0;
      double raw_s = 0.0, env_s = 0.0;
      while (raw_s + env_s < options.seconds) {
        Clock::time_point t = Clock::now();
        raw_steps += raw.Slice();
        raw_s += Seconds(t);
        t = Clock::now();
        env_steps += env.Slice();
        env_s += Seconds(t);
      }
      raw_rates.push_back(raw_steps / raw_s);
      env_rates.push_back(env_steps / env_s);
    }
    BenchResult b;
    b.threads = threads;
    b.env_steps_per_s = Median(env_rates);
    b.physics_steps_per_s = b.env_steps_per_s * per_agent_step;
    b.raw_mj_step_per_s = Median(raw_rates);
    b.ratio = b.physics_steps_per_s / b.raw_mj_step_per_s;
    b.setup_s = setup_s;
    results.push_back(b);
  }
  return results;
}

}  // namespace airpilot
