// Checkpoint files: what is written reads back; any damaged byte, and any non-finite weight, is
// refused whole (airpilot::BadInputError, the CLI's exit 2) naming the file.
#include "experiments/run/checkpoint.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "agents/ppo/ppo_trainer.h"
#include "common/atomic_file.h"
#include "common/errors.h"
#include "experiments/config/config_loader.h"
#include "experiments/config/env_setup.h"
#include "experiments/config/toml_writer.h"
#include "experiments/run/training.h"
#include "experiments/run/training_curves.h"
#include "tests/support/field_list_check.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

agents::PpoParams SmallParams() {
  agents::PpoParams p;
  p.n_steps = 16;
  p.batch_size = 16;
  p.hidden_size = 8;
  return p;
}

void WriteTrainer(const std::string& path, const agents::PpoTrainer& trainer) {
  WriteCheckpointFile(path, "[run]\nseed = 1\n", [&](std::ostream& out) { trainer.Save(out); });
}

std::string ReadTrainer(const std::string& path) {
  return ReadCheckpointFile(path, [](std::istream& in) { agents::PpoTrainer::FromCheckpoint(in); });
}

std::string Refusal(const std::string& path) {
  try {
    ReadTrainer(path);
  } catch (const airpilot::BadInputError& e) {
    return e.what();
  }
  return "";
}

// Rewrites the CRC-32 at the end so that it matches the (edited) bytes before it.
void Reseal(std::string& bytes) {
  const uint32_t crc = static_cast<uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size() - 4));
  std::memcpy(bytes.data() + bytes.size() - 4, &crc, 4);
}

TEST(CheckpointTest, RoundTripsAndEveryFlippedByteIsRefused) {
  const testing::TempDir dir("checkpoint_test");
  const std::string path = (dir.path() / "a.ckpt").string();
  const agents::PpoTrainer trainer(3, 1, 1, SmallParams());
  WriteTrainer(path, trainer);
  EXPECT_EQ(ReadTrainer(path), "[run]\nseed = 1\n");
  const std::string bytes = ReadFileBytes(path);
  // Every 97th byte, from the header through the weights to the CRC itself.
  for (size_t at = 0; at < bytes.size(); at += 97) {
    std::string damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x10);
    WriteFileAtomically(path, damaged);
    EXPECT_NE(Refusal(path).find("a.ckpt"), std::string::npos) << "byte " << at;
  }
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 1;
  WriteFileAtomically(path, flipped);
  EXPECT_NE(Refusal(path).find("CRC-32"), std::string::npos) << Refusal(path);
}

TEST(CheckpointTest, NonFiniteWeightsAreRefusedEvenWithAValidChecksum) {
  const testing::TempDir dir("checkpoint_test");
  const std::string path = (dir.path() / "nan.ckpt").string();
  WriteTrainer(path, agents::PpoTrainer(3, 1, 1, SmallParams()));
  std::string bytes = ReadFileBytes(path);
  // The network's weights follow the "NETW" tag and the vector's length (int64).
  const size_t weights = bytes.find("NETW") + 4 + 8;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(bytes.data() + weights + 4 * 5, &nan, sizeof(nan));
  Reseal(bytes);
  WriteFileAtomically(path, bytes);
  const std::string why = Refusal(path);
  EXPECT_NE(why.find("nan.ckpt"), std::string::npos) << why;
  EXPECT_NE(why.find("non-finite network parameters"), std::string::npos) << why;
}

// Flips one byte of `path` in place (through the atomic writer: the test's own edit is whole).
void FlipByte(const std::string& path, size_t at) {
  std::string bytes = ReadFileBytes(path);
  bytes[at] = static_cast<char>(bytes[at] ^ 0x10);
  WriteFileAtomically(path, bytes);
}

// What `read` refuses (airpilot::BadInputError's message), or "" when it accepts.
std::string RefusalOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const airpilot::BadInputError& e) {
    return e.what();
  }
  return "";
}

// Every way a checkpoint is read checks its CRC-32 before using any of it, the ones that read only
// a part of it included: a byte flipped past the part they read (the env state and the curves
// after the policy) is refused all the same. The paths: eval's and mission's LoadPolicy,
// train --resume without --config (the stored config only), and RunTraining's resume (train
// --resume, and a sweep run started from a training-store snapshot, which resumes the copied
// snapshot). Python's SB3 runs read their .curves files through ReadCheckpointFile, whole.
TEST(CheckpointTest, EveryReadPathRefusesAFlippedByte) {
  const testing::TempDir dir("checkpoint_test");
  const std::string out = (dir.path() / "train").string();
  RunConfig config;
  std::vector<config::Section> sections = RunSections(config);
  config::LoadConfig("",
                     {"train.env=pendulum", "train.timesteps=64", "train.checkpoint_interval=32",
                      "train.eval_interval=0", "train.eval_episodes=1", "pendulum.num_envs=1",
                      "ppo.n_steps=32", "ppo.batch_size=32", "ppo.n_epochs=1"},
                     sections);
  const std::string toml = config::ToToml(sections);
  TrainOptions options;
  options.out_dir = out;
  RunTraining(config, toml, options);
  const std::string checkpoint = out + "/checkpoint.ckpt";
  const std::string final_path = out + "/final.ckpt";
  const std::string good = ReadFileBytes(checkpoint);
  ASSERT_NE(LoadPolicy(final_path).policy, nullptr);

  // Near the end: in the training curves, after the policy and the env state.
  const size_t late = good.size() - 12;
  FlipByte(final_path, ReadFileBytes(final_path).size() - 12);
  std::string why = RefusalOf([&] { LoadPolicy(final_path); });
  EXPECT_NE(why.find("final.ckpt: corrupt: its CRC-32 does not match"), std::string::npos) << why;
  FlipByte(checkpoint, late);
  why = RefusalOf([&] {
    ReadCheckpointFile(
        checkpoint, [](std::istream&) {}, false);
  });
  EXPECT_NE(why.find("checkpoint.ckpt: corrupt: its CRC-32 does not match"), std::string::npos)
      << why;
  options.resume = true;
  config.train.timesteps = 128;
  why = RefusalOf([&] { RunTraining(config, toml, options); });
  EXPECT_NE(why.find("checkpoint.ckpt: corrupt: its CRC-32 does not match"), std::string::npos)
      << why;
  EXPECT_EQ(ReadFileBytes(checkpoint).substr(0, late), good.substr(0, late));  // kept as it was
  // Put back, the same checkpoint resumes.
  WriteFileAtomically(checkpoint, good);
  EXPECT_EQ(RunTraining(config, toml, options).timesteps, 128);
}

TEST(CheckpointTest, NonFinitePartNamesThePart) {
  agents::PpoTrainer trainer(3, 1, 1, SmallParams());
  agents::PpoState s = trainer.state();
  EXPECT_EQ(agents::NonFinitePart(s), "");
  s.adam.v[0] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(agents::NonFinitePart(s), "Adam moments");
  s = trainer.state();
  s.observation_rms.count = std::nan("");
  EXPECT_EQ(agents::NonFinitePart(s), "observation statistics");
}

// Every member of the training curves' records is in its type's field list, so a checkpoint
// holds all of them (and no padding).
TEST(CheckpointTest, EveryCurveRecordMemberIsInItsTypesFieldList) {
  testing::ExpectFieldListCoversItsType(EpisodeRecord{}, "EpisodeRecord");
  testing::ExpectFieldListCoversItsType(LegRecord{}, "LegRecord");
  testing::ExpectFieldListCoversItsType(EvalRecord{}, "EvalRecord");
  testing::ExpectFieldListCoversItsType(agents::PpoStats{}, "PpoStats");
}

}  // namespace
}  // namespace airpilot
