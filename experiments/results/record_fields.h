// Record fields: one table per record type (leg metrics, evaluation summaries, PPO updates,
// episodes) of column name, unit and accessors; the HDF5 tables and the report read these, so a
// field is named and unit-labelled in one place.
#pragma once

#include <string>
#include <vector>

#include "agents/ppo/ppo_trainer.h"
#include "envs/leg_metrics.h"
#include "experiments/run/evaluation.h"
#include "experiments/run/training_curves.h"

namespace airpilot {

template <class T>
struct Field {
  std::string name;
  std::string units;
  std::string doc;
  double (*get)(const T&);
  void (*set)(T&, double);
};

const std::vector<Field<LegMetrics>>& LegFields();
const std::vector<Field<EvaluationSummary>>& SummaryFields();
const std::vector<Field<agents::PpoStats>>& UpdateFields();
const std::vector<Field<EpisodeRecord>>& EpisodeFields();

}  // namespace airpilot
