// DroneVecEnv: the generic core::VecEnv over DroneEnv, built from an EnvConfig (env i seeded
// config.vec_env.seed + i, threads from config.vec_env.threads).
#pragma once

#include <memory>

#include "envs/core/vec_env.h"
#include "envs/drone_env.h"

namespace airpilot {

using core::BatchMatrix;

inline core::VecEnvOptions VecEnvOptionsOf(const VecEnvParams& p) {
  return {p.num_envs, p.threads, static_cast<uint64_t>(p.seed)};
}

class DroneVecEnv : public core::VecEnv<DroneEnv> {
 public:
  DroneVecEnv(std::shared_ptr<const QuadrotorModel> model, const EnvConfig& config)
      : core::VecEnv<DroneEnv>(VecEnvOptionsOf(config.vec_env), model, config) {}
};

}  // namespace airpilot
