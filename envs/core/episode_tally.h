// EpisodeTally: each step's reward -> the running episode's return and length; the one place an
// episode return is summed (the task's step info, PPO's episode statistics, the Python VecEnv's
// Monitor entry).
#pragma once

#include <cstdint>

namespace airpilot::core {

struct EpisodeTally {
  double episode_return = 0.0;  // sum of the rewards so far
  int64_t length = 0;           // steps so far

  // Counts one step that earned `reward`.
  void Add(double reward) {
    episode_return += reward;
    ++length;
  }
  // -> the tally so far, and starts a new episode.
  EpisodeTally TakeAndClear() {
    const EpisodeTally done = *this;
    *this = {};
    return done;
  }

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.episode_return, s.length);
  }
};

}  // namespace airpilot::core
