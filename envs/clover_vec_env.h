// CloverVecEnv: the generic core::VecEnv over CloverEnv, built from an EnvConfig (env i seeded
// config.vec_env.seed + i, threads from config.vec_env.threads).
#pragma once

#include <memory>

#include "envs/clover_env.h"
#include "envs/core/vec_env.h"

namespace airpilot {

using core::BatchMatrix;

inline core::VecEnvOptions VecEnvOptionsOf(const VecEnvParams& p) {
  return {p.num_envs, p.threads, static_cast<uint64_t>(p.seed)};
}

class CloverVecEnv : public core::VecEnv<CloverEnv> {
 public:
  CloverVecEnv(std::shared_ptr<const CloverModel> model, const EnvConfig& config)
      : core::VecEnv<CloverEnv>(VecEnvOptionsOf(config.vec_env), model, config) {}
};

}  // namespace airpilot
