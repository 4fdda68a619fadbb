// The PPO checkpoint format, version 1: "AIRPPOCK", the version, the architecture (ARCH) and the
// hyperparameters by name (PARM), then the training state (NETW, ADAM, NORM, RNGS, PROG, END!),
// every field written by itself (common/binary_io.h). PpoTrainer's Save, Load and FromCheckpoint
// write and read it through these; the env's state and the rest follow it in a checkpoint file.
#pragma once

#include <cstdint>
#include <string>

#include "agents/ppo/actor_critic.h"
#include "agents/ppo/ppo_params.h"
#include "agents/ppo/ppo_trainer.h"
#include "common/binary_io.h"

namespace airpilot::agents::ppo_checkpoint {

// What must agree between a checkpoint and the trainer that loads it.
struct Architecture {
  int32_t observation_size = 0;
  int32_t action_size = 0;
  int32_t num_envs = 0;
  int32_t hidden_size = 0;
  int32_t hidden_layers = 0;
  uint8_t shared_trunk = 0;
  uint8_t normalize_observations = 0;
  int64_t parameter_count = 0;

  bool operator==(const Architecture&) const = default;

  std::string ToString() const;
};

Architecture ArchitectureOf(const ActorCriticLayout& layout, int num_envs, const PpoParams& params);

struct Header {
  Architecture architecture;
  PpoParams params;
};

// The magic, the version, the architecture and the hyperparameters (walking Describe).
void WriteHeader(BinaryWriter& w, const Architecture& architecture, const PpoParams& params);
// Throws std::runtime_error on another magic or version, or a truncated or corrupt header.
Header ReadHeader(BinaryReader& r);

void WriteState(BinaryWriter& w, const PpoState& s);
// Reads into `s`, whose vectors are already sized by the trainer's architecture. Throws
// std::runtime_error on a truncated or corrupt stream and on a non-finite part (NonFinitePart).
void ReadState(BinaryReader& r, PpoState& s);

}  // namespace airpilot::agents::ppo_checkpoint
