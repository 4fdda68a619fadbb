// RunningMeanStd: batches of observations -> running per-feature mean and variance (Chan et
// al.'s parallel update, as SB3's RunningMeanStd) -> Normalize: clip((x - mean) /
// sqrt(var + eps), -clip, clip), as SB3's VecNormalize does for observations.
#pragma once

#include <Eigen/Core>

#include "envs/core/vector_env.h"

namespace airpilot::agents {

using core::BatchMatrix;

struct RunningMeanStd {
  Eigen::VectorXd mean;
  Eigen::VectorXd var;
  double count = 1e-4;  // SB3's epsilon: the prior weight of mean 0, var 1
};

// VecNormalize's defaults.
inline constexpr double kObservationClip = 10.0;
inline constexpr double kObservationEps = 1e-8;

RunningMeanStd MakeRunningMeanStd(int size);

// Folds the rows of `batch` in as one batch (population variance of the batch).
void UpdateRunningMeanStd(const BatchMatrix& batch, RunningMeanStd& rms);

// out (same shape as in, sized by the caller) = the normalised rows, computed in double.
void NormalizeObservations(const RunningMeanStd& rms, const Eigen::Ref<const BatchMatrix>& in,
                           Eigen::Ref<BatchMatrix> out);

}  // namespace airpilot::agents
