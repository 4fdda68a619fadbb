// VectorEnv: a batch of actions (num_envs x action_size, row-major, one env per row) -> one step
// of every env -> observations, rewards and separate terminated/truncated flags in batch
// buffers; a finished env is reset at once and its last observation kept in
// final_observations. What agents (PPO) step and training checkpoints: it names no concrete env,
// so agents/ knows nothing of MuJoCo. One virtual call per batch step, none per env or physics
// step.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "envs/core/env.h"

namespace airpilot::core {

using BatchMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class VectorEnv {
 public:
  virtual ~VectorEnv() = default;
  virtual const EnvSpec& spec() const = 0;  // of each env (they are alike)
  virtual int num_envs() const = 0;
  int observation_size() const { return spec().observation_size; }
  int action_size() const { return spec().action_size; }

  virtual void Reset() = 0;                           // resets every env
  virtual void Step(const BatchMatrix& actions) = 0;  // auto-resets finished envs

  virtual const BatchMatrix& observations() const = 0;
  virtual const BatchMatrix& final_observations() const = 0;  // rows valid where done
  virtual const Eigen::VectorXf& rewards() const = 0;
  virtual const std::vector<uint8_t>& terminated() const = 0;
  virtual const std::vector<uint8_t>& truncated() const = 0;

  // Every env's state and the batch buffers, for checkpoints: an env read back steps on exactly
  // as the written one did. ReadState throws std::runtime_error on a truncated stream or one
  // written by an env of another shape.
  virtual void WriteState(std::ostream& out) const = 0;
  virtual void ReadState(std::istream& in) = 0;
};

// Clips every row of `actions` to the spec's bounds (as SB3 does with a Box action space before
// stepping, np.clip keeping NaN: the env flags a NaN action invalid); does nothing for a spec
// without action bounds.
inline void ClipToActionBounds(const EnvSpec& spec, BatchMatrix& actions) {
  if (!spec.HasActionBounds()) return;
  for (int j = 0; j < actions.cols(); ++j) {
    const float lo = spec.action_low[j];
    const float hi = spec.action_high[j];
    for (Eigen::Index i = 0; i < actions.rows(); ++i) {
      float& a = actions(i, j);
      if (a < lo) a = lo;  // NaN compares false both ways and stays NaN
      if (a > hi) a = hi;
    }
  }
}

}  // namespace airpilot::core
