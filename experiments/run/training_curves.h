// TrainingCurves: what a training run records for plots (per episode, per target leg with the
// gains flown, per evaluation, per update), kept as plain records that the HDF5 writer of the
// experiments issue will take as they are; written into checkpoints so that a resumed run ends
// with the same curves as an uninterrupted one.
#pragma once

#include <cstdint>
#include <vector>

#include "agents/ppo/ppo_trainer.h"
#include "common/binary_io.h"
#include "envs/leg_metrics.h"
#include "experiments/run/evaluation.h"

namespace airpilot {

struct EpisodeRecord {
  int64_t timestep = 0;  // env steps of the run (all envs) when the episode ended
  int env = 0;
  double episode_return = 0.0;
  int length = 0;

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.timestep, s.env, s.episode_return, s.length);
  }
};

struct LegRecord {
  int64_t timestep = 0;
  int env = 0;
  LegMetrics leg;
  double mean_kp = 0.0, mean_ki = 0.0, mean_kd = 0.0;  // gains flown, averaged over the leg

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.timestep, s.env, s.leg, s.mean_kp, s.mean_ki, s.mean_kd);
  }
};

struct EvalRecord {
  int64_t timestep = 0;
  EvaluationSummary summary;

  // Every member, for checkpoints (common/binary_io.h Field): list each member added.
  template <typename Self, typename Visit>
  static void Fields(Self& s, Visit&& visit) {
    visit(s.timestep, s.summary);
  }
};

struct TrainingCurves {
  std::vector<EpisodeRecord> episodes;
  std::vector<LegRecord> legs;
  std::vector<EvalRecord> evaluations;
  std::vector<agents::PpoStats> updates;

  void Write(BinaryWriter& out) const;
  void Read(BinaryReader& in);
};

}  // namespace airpilot
