// The envs for Python. PySingleEnv: one C++ env, Gymnasium's step semantics (no auto-reset; the
// Python side enforces reset after an end). PyVecEnv: a core::VecEnv on its thread pool
// (auto-reset, final observations), stepped with the GIL released; actions copied in and the
// batch buffers copied out, one memcpy each, plus one small info dict per env. One thread at a
// time per env (EnvUse); an env whose step raised (a MuJoCo error) refuses further calls.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "envs/core/episode_tally.h"
#include "envs/drone_env.h"
#include "envs/drone_vec_env.h"
#include "envs/pendulum/pendulum_env.h"
#include "envs/track/track_env.h"
#include "py_arrays.h"
#include "py_render.h"

namespace airpilot::python {

// An env steps with the GIL released, so a second Python thread can enter the same env meanwhile:
// two threads in one env race on its state (a segfault), and two in one VecEnv's thread pool
// deadlock it. Every call that touches an env holds one Entry; a call that finds the env in use
// raises RuntimeError instead of waiting, since taking turns would interleave two threads' steps
// in one episode and hide the bug (Gymnasium's and SB3's envs are one thread's, as ours). An env
// that threw while stepping (a MuJoCo error) is left half-stepped: every later call names that.
class EnvUse {
 public:
  class Entry {
   public:
    Entry(EnvUse& use, const char* what) : use_(use) {
      if (use_.in_use_.exchange(true, std::memory_order_acquire)) {
        throw std::runtime_error(
            std::string(what) +
            ": this env is in use by another thread (an env is stepped by one thread at a "
            "time: give each thread its own env)");
      }
      if (!use_.failure_.empty()) {
        use_.in_use_.store(false, std::memory_order_release);
        throw std::runtime_error(std::string(what) + ": this env failed in an earlier call (" +
                                 use_.failure_ + "): make a new one");
      }
    }
    ~Entry() { use_.in_use_.store(false, std::memory_order_release); }
    Entry(const Entry&) = delete;
    Entry& operator=(const Entry&) = delete;
    // Runs f; if it throws, the env is marked failed with the exception's message.
    template <class F>
    auto Run(F&& f) {
      try {
        return f();
      } catch (const std::exception& e) {
        use_.failure_ = e.what();
        throw;
      }
    }

   private:
    EnvUse& use_;
  };

 private:
  std::atomic<bool> in_use_{false};
  std::string failure_;  // written and read by the Entry's holder only
};

template <class E>
class PySingleEnv {
 public:
  template <class... Args>
  explicit PySingleEnv(uint64_t seed, const Args&... args)
      : env_(std::make_unique<E>(args..., seed)) {
    observation_.resize(env_->spec().observation_size);
  }
  py::dict spec() const { return SpecDict(env_->spec()); }
  void Seed(uint64_t seed) {
    EnvUse::Entry entry(use_, "seed");
    env_->Seed(seed);
  }
  py::array_t<float> Reset() {
    EnvUse::Entry entry(use_, "reset");
    entry.Run([&] { env_->Reset(observation_.data()); });
    if (renderer_) renderer_->OnReset();
    return Row(observation_.data(), static_cast<int>(observation_.size()));
  }
  py::tuple Step(const FloatArray& action) {
    EnvUse::Entry entry(use_, "step");
    CheckAction(action, env_->spec().action_size);
    core::StepResult r;
    {
      py::gil_scoped_release release;
      r = entry.Run([&] { return env_->Step(action.data(), observation_.data()); });
    }
    if constexpr (std::is_same_v<E, DroneEnv>) {
      if (renderer_) renderer_->OnStep(*env_);
    }
    return py::make_tuple(Row(observation_.data(), static_cast<int>(observation_.size())), r.reward,
                          r.terminated, r.truncated, InfoDict(env_->info()));
  }
  // Frames for render_mode="rgb_array" (the Clover only); the renderer follows the env from now.
  void EnableRendering(const render::RenderParams& params) {
    renderer_ = std::make_unique<LiveRenderer>(params);
  }
  py::array_t<uint8_t> Render() {
    EnvUse::Entry entry(use_, "render");
    if constexpr (std::is_same_v<E, DroneEnv>) {
      if (renderer_) return renderer_->Render(*env_);
    }
    throw py::value_error("this env was made without render_mode=\"rgb_array\"");
  }
  E& env() { return *env_; }
  EnvUse& use() { return use_; }

 private:
  EnvUse use_;
  std::unique_ptr<E> env_;
  std::vector<float> observation_;
  std::unique_ptr<LiveRenderer> renderer_;
};

template <class V>
class PyVecEnv {
 public:
  explicit PyVecEnv(std::shared_ptr<V> vec)
      : vec_(std::move(vec)),
        episodes_(vec_->num_envs()),
        start_(std::chrono::steady_clock::now()) {
    actions_.setZero(vec_->num_envs(), vec_->spec().action_size);
  }
  int num_envs() const { return vec_->num_envs(); }
  int threads() const { return vec_->threads(); }
  py::dict spec() const { return SpecDict(vec_->spec()); }
  V& vec() { return *vec_; }

  py::array_t<float> Reset() {
    EnvUse::Entry entry(use_, "reset");
    {
      py::gil_scoped_release release;
      entry.Run([&] { vec_->Reset(); });
    }
    std::fill(episodes_.begin(), episodes_.end(), core::EpisodeTally{});
    return Matrix(vec_->observations());
  }

  // Re-seeds env i with seeds[i] where given (SB3's VecEnv.seed: the next reset draws from it).
  void Seed(const std::vector<std::optional<uint64_t>>& seeds) {
    EnvUse::Entry entry(use_, "seed");
    if (static_cast<int>(seeds.size()) != vec_->num_envs()) {
      throw py::value_error("seed: " + std::to_string(seeds.size()) + " seeds for " +
                            std::to_string(vec_->num_envs()) + " envs");
    }
    for (int i = 0; i < vec_->num_envs(); ++i) {
      if (seeds[i]) vec_->env(i).Seed(*seeds[i]);
    }
  }

  // -> (observations, rewards, terminated, truncated, final_observations, infos, legs): infos[i]
  // holds env i's step info and, when its episode ended, SB3's Monitor entry "episode" = {"r",
  // "l", "t"}; legs lists the envs whose info has a finished leg's metrics.
  py::tuple Step(const FloatArray& actions) {
    EnvUse::Entry entry(use_, "step");
    const int n = vec_->num_envs(), a = vec_->spec().action_size;
    if (actions.ndim() != 2 || actions.shape(0) != n || actions.shape(1) != a) {
      throw py::value_error("actions must have shape (" + std::to_string(n) + ", " +
                            std::to_string(a) + ")");
    }
    std::memcpy(actions_.data(), actions.data(), sizeof(float) * n * a);
    {
      py::gil_scoped_release release;
      entry.Run([&] { vec_->Step(actions_); });
    }
    py::array_t<float> rewards(n);
    py::array_t<bool> terminated(n), truncated(n);
    py::list infos, legs;
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    for (int i = 0; i < n; ++i) {
      const float reward = vec_->rewards()[i];
      rewards.mutable_at(i) = reward;
      terminated.mutable_at(i) = vec_->terminated()[i] != 0;
      truncated.mutable_at(i) = vec_->truncated()[i] != 0;
      py::dict info = InfoDict(vec_->infos()[i]);
      if (info.contains("leg_json")) legs.append(i);
      episodes_[i].Add(reward);
      if (vec_->terminated()[i] || vec_->truncated()[i]) {
        const core::EpisodeTally done = episodes_[i].TakeAndClear();
        py::dict episode;
        episode["r"] = done.episode_return;
        episode["l"] = done.length;
        episode["t"] = t;
        info["episode"] = episode;
      }
      infos.append(std::move(info));
    }
    return py::make_tuple(Matrix(vec_->observations()), rewards, terminated, truncated,
                          Matrix(vec_->final_observations()), infos, legs);
  }

 private:
  EnvUse use_;
  std::shared_ptr<V> vec_;
  core::BatchMatrix actions_;
  std::vector<core::EpisodeTally> episodes_;
  std::chrono::steady_clock::time_point start_;
};

using DroneSingle = PySingleEnv<DroneEnv>;
using PendulumSingle = PySingleEnv<pendulum::PendulumEnv>;
using DroneVector = PyVecEnv<DroneVecEnv>;
using PendulumVector = PyVecEnv<pendulum::PendulumVecEnv>;
using TrackSingle = PySingleEnv<TrackEnv>;
using TrackVector = PyVecEnv<TrackVecEnv>;

// The env classes and their factories (config path, `--set` overrides) in module m.
void BindEnvs(py::module_& m);

}  // namespace airpilot::python
