// Checkpoint files: what is written reads back; any damaged byte, and any non-finite weight, is
// refused whole (std::invalid_argument, the CLI's exit 2) naming the file.
#include "experiments/run/checkpoint.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "agents/ppo/ppo_trainer.h"
#include "common/atomic_file.h"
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
  } catch (const std::invalid_argument& e) {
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

}  // namespace
}  // namespace airpilot
