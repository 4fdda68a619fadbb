// Record fields: one table per record type (leg metrics, evaluation summaries, PPO updates,
// episodes) of column name, unit, meaning, kind and accessors. Every writer reads these: the HDF5
// tables and attributes, the --json outputs of eval and train, the text tables, the report and
// docs/metrics.md (`airpilot metrics`), so a metric is named, unit-labelled and defined once.
#pragma once

#include <string>
#include <type_traits>
#include <vector>

#include "agents/ppo/ppo_trainer.h"
#include "envs/leg_metrics.h"
#include "experiments/run/evaluation.h"
#include "experiments/run/training_curves.h"

namespace airpilot {

// What a value is, for writers that are not all doubles (JSON, text): HDF5 stores every kind as
// a double column.
enum class FieldKind { kReal, kCount, kFlag };

template <class M>
constexpr FieldKind KindOf() {
  if constexpr (std::is_same_v<M, bool>) return FieldKind::kFlag;
  if constexpr (std::is_integral_v<M>) return FieldKind::kCount;
  return FieldKind::kReal;
}

template <class T>
struct Field {
  std::string name;   // HDF5 column or attribute
  std::string units;  // "" for dimensionless ("1" in HDF5)
  std::string doc;    // the meaning: HDF5 "doc" attribute and docs/metrics.md
  double (*get)(const T&);
  void (*set)(T&, double);
  FieldKind kind = FieldKind::kReal;
  // The JSON key; the three components of a vector share theirs and are written as one array.
  std::string json;
  int precision = -1;  // decimals in text tables (eval, train, report); -1: left out of them
};

const std::vector<Field<LegMetrics>>& LegFields();
const std::vector<Field<EvaluationSummary>>& SummaryFields();
const std::vector<Field<agents::PpoStats>>& UpdateFields();
const std::vector<Field<EpisodeRecord>>& EpisodeFields();

// The field named `name` (its HDF5 name), or nullptr.
template <class T>
const Field<T>* FindField(const std::vector<Field<T>>& fields, const std::string& name) {
  for (const Field<T>& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

}  // namespace airpilot
