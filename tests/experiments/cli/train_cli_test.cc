// `airpilot train` and `airpilot eval` with trained policies, as a user runs them: outputs,
// resume after a kill, and the bad inputs that must exit with 2 and lose nothing.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/airpilot_command.h"
#include "tests/support/temp_dir.h"

namespace {

using airpilot::testing::Airpilot;
using airpilot::testing::CommandRun;
using airpilot::testing::Sh;

namespace fs = std::filesystem;

std::string Bin() { return std::string(AIRPILOT_BINARY_DIR) + "/bin/airpilot "; }

std::string Fresh(const std::string& name) {
  const fs::path dir = airpilot::testing::TestTempFolder() / name;  // removed when the test ends
  fs::remove_all(dir);
  return dir.string();
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Small budget: two updates of 1024 steps.
const std::string kSmall = " --timesteps 2048 --set ppo.n_steps=1024 --set train.eval_episodes=3";

TEST(TrainCliTest, PendulumTrainsAndReportsItsReturn) {
  const std::string out = Fresh("pendulum");
  const CommandRun r =
      Sh(Bin() + "train --config " + AIRPILOT_SOURCE_DIR +
         "/experiments/configs/pendulum.toml --timesteps 4096 --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"mean_return\":-"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"wall_s\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out + "/final.ckpt"));
}

TEST(TrainCliTest, TheTrackTaskTrainsThroughTheRegistry) {
  const std::string out = Fresh("track");
  const CommandRun r =
      Sh(Bin() + "train --task track --set track.shape=circle --set track.size=1.5" +
         " --set track.period=8 --set track.laps=1" + kSmall + " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"task\":\"track\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"episodes\":"), std::string::npos) << r.output;  // 200-step laps
  EXPECT_NE(r.output.find("\"mean_return\":-"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out + "/final.ckpt"));
  // A reference the arena cannot hold is refused before anything is trained.
  const std::string bad = Fresh("track_bad");
  const CommandRun b = Sh(Bin() + "train --task track --set track.size=9 --out " + bad);
  EXPECT_EQ(b.exit_code, 2) << b.output;
  EXPECT_NE(b.output.find("track.size"), std::string::npos) << b.output;
  EXPECT_FALSE(fs::exists(bad + "/final.ckpt"));
}

TEST(TrainCliTest, CloverPolicyIsEvaluatedWithItsGainSchedule) {
  const std::string out = Fresh("clover");
  const CommandRun r = Sh(Bin() + "train" + kSmall + " --out " + out + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"\"nav_error_m\"", "\"effective_speed_mps\"", "\"success_rate\""}) {
    EXPECT_NE(r.output.find(key), std::string::npos) << key;
  }
  const CommandRun e = Sh(Bin() + "eval --controller airpilot --checkpoint " + out +
                          "/final.ckpt --episodes 2 --json");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_NE(e.output.find("\"gain_schedule\":{\"time_s\":[0.04,"), std::string::npos) << e.output;
  EXPECT_NE(e.output.find("\"kp\":["), std::string::npos);
  EXPECT_NE(e.output.find("\"success_rate\":1,"), std::string::npos)
      << "airpilot reaches its targets";
  const CommandRun s = Sh(Bin() + "eval --controller steady-state --checkpoint " + out +
                          "/final.ckpt --episodes 2 --json --set train.eval_episodes=3");
  EXPECT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("\"success_rate\":1,"), std::string::npos)
      << "steady-state reaches its targets";
  // A gains policy cannot fly pure-drl, which needs velocity actions.
  const CommandRun p =
      Sh(Bin() + "eval --controller pure-drl --checkpoint " + out + "/final.ckpt --episodes 1");
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_NE(p.output.find("velocity"), std::string::npos) << p.output;
}

// pure-drl: PPO giving velocity setpoints. The paper's scalar observation carries no direction,
// so it flies with the rich one (error vector, velocity, integral, body axis) and the dense
// reward; 40,960 steps reach every evaluation target for seeds 0-3 (measured).
TEST(TrainCliTest, PureDrlReachesATargetInCalmAir) {
  const std::string out = Fresh("pure_drl");
  const CommandRun t = Sh(Bin() +
                          "train --timesteps 40960 --seed 0 --set task.action_mode=velocity "
                          "--set task.observation=rich --set reward.variant=dense "
                          "--set train.eval_interval=0 --set train.eval_episodes=4 --out " +
                          out);
  ASSERT_EQ(t.exit_code, 0) << t.output;
  const CommandRun e = Sh(Bin() + "eval --controller pure-drl --checkpoint " + out +
                          "/final.ckpt --episodes 4 --json");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_NE(e.output.find("\"success_rate\":1,"), std::string::npos) << e.output;
  EXPECT_NE(e.output.find("\"crash_rate\":0,"), std::string::npos) << e.output;
}

// The JSON of a command without its wall time (the only field that may differ between runs).
std::string WithoutWallTime(std::string json) {
  const size_t at = json.find("\"wall_s\":");
  if (at == std::string::npos) return json;
  const size_t end = json.find_first_of(",}", at);
  return json.erase(at, end - at + 1);
}

// Killed with SIGKILL after its first checkpoint, then resumed: the run ends where an
// uninterrupted one ends: the same final evaluation, and the same policy flying the same
// evaluation numbers to the last bit (doubles are printed shortest-round-trip).
TEST(TrainCliTest, ResumeAfterAKillEndsWhereAnUninterruptedRunEnds) {
  const std::string args =
      " --timesteps 8192 --set ppo.n_steps=1024 --set train.checkpoint_interval=1024"
      " --set train.eval_episodes=2 --set vec_env.num_envs=2 --threads 2 --json";
  const std::string whole = Fresh("whole");
  const CommandRun w = Sh(Bin() + "train" + args + " --out " + whole);
  ASSERT_EQ(w.exit_code, 0) << w.output;
  const std::string killed = Fresh("killed");
  Sh("(" + Bin() + "train" + args + " --out " + killed + " & pid=$!; while [ ! -f " + killed +
     "/checkpoint.ckpt ]; do sleep 0.01; done; kill -9 $pid; wait $pid)");
  const CommandRun r = Sh(Bin() + "train --resume --json --out " + killed);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto without_path = [](std::string s, const std::string& dir) {
    for (size_t at; (at = s.find(dir)) != std::string::npos;) s.erase(at, dir.size());
    return s;
  };
  EXPECT_EQ(without_path(WithoutWallTime(w.output), whole),
            without_path(WithoutWallTime(r.output), killed));
  const std::string eval = "eval --controller airpilot --episodes 3 --json --checkpoint ";
  EXPECT_EQ(WithoutWallTime(Sh(Bin() + eval + whole + "/final.ckpt").output),
            WithoutWallTime(Sh(Bin() + eval + killed + "/final.ckpt").output));
  // And the same final checkpoint, byte for byte: the policy, the env states, the curves.
  const std::string final_bytes = Bytes(whole + "/final.ckpt");
  ASSERT_FALSE(final_bytes.empty());
  EXPECT_TRUE(final_bytes == Bytes(killed + "/final.ckpt"))
      << "the resumed run's final.ckpt differs from the uninterrupted run's";
}

TEST(TrainCliTest, BadHyperparametersAreBadInput) {
  const std::string out = Fresh("bad");
  CommandRun r = Sh(Bin() + "train --set ppo.learning_rate=-1 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("ppo.learning_rate"), std::string::npos) << r.output;
  r = Sh(Bin() + "train --set ppo.batch_size=4096 --set ppo.n_steps=1024 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("batch_size"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out + "/checkpoint.ckpt"));
}

TEST(TrainCliTest, AnExistingRunIsNeverOverwritten) {
  const std::string out = Fresh("existing");
  ASSERT_EQ(Sh(Bin() + "train" + kSmall + " --out " + out).exit_code, 0);
  const std::string before = Bytes(out + "/checkpoint.ckpt");
  const CommandRun again = Sh(Bin() + "train" + kSmall + " --out " + out);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("--resume"), std::string::npos) << again.output;
  EXPECT_EQ(Bytes(out + "/checkpoint.ckpt"), before);
}

TEST(TrainCliTest, TruncatedOrForeignCheckpointsAreBadInput) {
  const std::string out = Fresh("truncated");
  ASSERT_EQ(Sh(Bin() + "train" + kSmall + " --out " + out).exit_code, 0);
  const std::string bytes = Bytes(out + "/final.ckpt");
  const std::string cut = out + "/cut.ckpt";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  CommandRun r = Sh(Bin() + "eval --controller airpilot --checkpoint " + cut + " --episodes 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cut.ckpt"), std::string::npos) << r.output;
  const std::string junk = out + "/junk.ckpt";
  std::ofstream(junk) << "not a checkpoint";
  EXPECT_EQ(Sh(Bin() + "eval --controller airpilot --checkpoint " + junk).exit_code, 2);
  // A policy of one observation layout refused for another.
  r = Sh(Bin() + "eval --controller airpilot --checkpoint " + out +
         "/final.ckpt --config /dev/null --set task.observation=rich --episodes 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  // A checkpoint of the format before the env states were written member by member (version
  // 3): refused by its version, with a message that says so, by eval and by --resume.
  std::string old_format = bytes;
  const int32_t old_version = 3;
  std::memcpy(old_format.data() + sizeof("AIRPILOT-CHECKPOINT"), &old_version, sizeof(int32_t));
  const std::string old_path = out + "/old.ckpt";
  std::ofstream(old_path, std::ios::binary) << old_format;
  r = Sh(Bin() + "eval --controller airpilot --checkpoint " + old_path + " --episodes 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("old.ckpt: checkpoint version 3, expected 4: written by another"),
            std::string::npos)
      << r.output;
  const std::string old_run = Fresh("old_run");
  fs::create_directories(old_run);
  fs::copy_file(old_path, old_run + "/checkpoint.ckpt");
  r = Sh(Bin() + "train --resume --out " + old_run);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("checkpoint version 3, expected 4"), std::string::npos) << r.output;
  EXPECT_EQ(Bytes(old_run + "/checkpoint.ckpt"), old_format);
  // A truncated checkpoint is not resumed from, and stays as it was.
  fs::copy_file(cut, out + "/checkpoint.ckpt", fs::copy_options::overwrite_existing);
  r = Sh(Bin() + "train --resume --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(Bytes(out + "/checkpoint.ckpt"), bytes.substr(0, bytes.size() / 3));
}

}  // namespace

namespace {

// Same seed, same thread count: the same trained policy, bit for bit (its evaluation numbers
// are printed shortest-round-trip, so any difference in a weight would show).
TEST(TrainCliTest, SameSeedSamePolicy) {
  const std::string a = Fresh("seed_a"), b = Fresh("seed_b");
  const std::string args = kSmall + " --seed 5 --json --set vec_env.num_envs=2 --threads 2";
  const CommandRun ra = Sh(Bin() + "train" + args + " --out " + a);
  const CommandRun rb = Sh(Bin() + "train" + args + " --out " + b);
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  const std::string eval = "eval --controller airpilot --episodes 2 --json --checkpoint ";
  const std::string ea = WithoutWallTime(Sh(Bin() + eval + a + "/final.ckpt").output);
  EXPECT_EQ(ea, WithoutWallTime(Sh(Bin() + eval + b + "/final.ckpt").output));
  const std::string other = Fresh("seed_c");
  Sh(Bin() + "train" + kSmall + " --seed 6 --json --set vec_env.num_envs=2 --out " + other);
  EXPECT_NE(ea, WithoutWallTime(Sh(Bin() + eval + other + "/final.ckpt").output));
}

}  // namespace

namespace {

// Two identical trainings write identical checkpoint files, byte for byte: no padding or other
// leftover memory reaches them (every env state is written member by member, through
// BinaryWriter::Field).
void ExpectIdenticalTrainingsWriteIdenticalBytes(const std::string& args) {
  const std::string a = Fresh("bytes_a"), b = Fresh("bytes_b");
  ASSERT_EQ(Sh(Bin() + "train" + args + " --out " + a).exit_code, 0);
  ASSERT_EQ(Sh(Bin() + "train" + args + " --out " + b).exit_code, 0);
  for (const char* file : {"/final.ckpt", "/checkpoint.ckpt"}) {
    const std::string bytes = Bytes(a + file);
    ASSERT_FALSE(bytes.empty()) << file;
    EXPECT_TRUE(bytes == Bytes(b + file)) << file << " differs between the two runs";
  }
}

TEST(TrainCliTest, IdenticalPendulumTrainingsWriteIdenticalCheckpointBytes) {
  ExpectIdenticalTrainingsWriteIdenticalBytes(" --env pendulum" + kSmall +
                                              " --set vec_env.num_envs=2 --threads 2");
}

// The drone with every disturbance that has state (gusts, sensor noise and latency, motor
// noise, randomisation): the cascade, the rotors, the wind, the sensor buffer, the legs.
TEST(TrainCliTest, IdenticalDroneTrainingsWriteIdenticalCheckpointBytes) {
  ExpectIdenticalTrainingsWriteIdenticalBytes(
      kSmall +
      " --set vec_env.num_envs=2 --threads 2 --set disturbances.wind_mode=random"
      " --set disturbances.gusts=dryden --set disturbances.noise_level=onboard"
      " --set disturbances.latency_s=0.01 --set disturbances.motor_noise_std=0.02"
      " --set disturbances.randomize_mass=0.1");
}

}  // namespace
