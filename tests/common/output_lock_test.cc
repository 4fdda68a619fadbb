// One writer per output: a second lock on the same output is refused naming the holder, the lock
// is free again when its holder ends, and nothing stays behind.
#include "common/output_lock.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/errors.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

TEST(OutputLockTest, ASecondWriterIsRefusedNamingTheHolder) {
  const testing::TempDir dir("output_lock_test");
  const std::string out = (dir.path() / "results.h5").string();
  {
    const OutputLock first(out, "sweep");
    EXPECT_TRUE(std::filesystem::exists(out + ".lock"));
    try {
      const OutputLock second(out, "merge");  // flock: another open file description conflicts
      FAIL() << "two writers held " << out;
    } catch (const airpilot::BadInputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("airpilot sweep (PID " + std::to_string(::getpid()) + ")"),
                std::string::npos)
          << what;
      EXPECT_NE(what.find("results.h5.lock"), std::string::npos) << what;
    }
  }
  EXPECT_FALSE(std::filesystem::exists(out + ".lock"));
  const OutputLock again(out, "run");  // free once its holder ended
  EXPECT_TRUE(std::filesystem::exists(out + ".lock"));
}

TEST(OutputLockTest, AStaleLockFileIsNotALock) {
  const testing::TempDir dir("output_lock_test");
  const std::string out = (dir.path() / "r.h5").string();
  { std::ofstream(out + ".lock") << "airpilot run (PID 1)\n"; }  // left by an exec'd learner
  EXPECT_NO_THROW(OutputLock(out, "run"));
}

// An output in a folder that does not exist, or with no name, is bad input (exit 2) named as such.
TEST(OutputLockTest, AMissingFolderOrAnEmptyPathIsBadInput) {
  const testing::TempDir dir("output_lock_test");
  const std::string output = (dir.path() / "missing" / "r.h5").string();
  try {
    const OutputLock lock(output, "run");
    FAIL();
  } catch (const airpilot::BadInputError& e) {
    EXPECT_EQ(std::string(e.what()),
              output + ": no such folder " + (dir.path() / "missing").string());
  }
  EXPECT_THROW(OutputLock("", "run"), airpilot::BadInputError);
}

// The lock is the file's, not the name's: a symlink to the output (existing or not yet), or a
// path through a linked folder, meets the same lock as the output's own name.
TEST(OutputLockTest, ALinkToTheOutputMeetsItsLock) {
  const testing::TempDir dir("output_lock_test");
  std::filesystem::create_directories(dir / "real");
  std::filesystem::create_symlink("real/r.h5", dir / "link.h5");  // dangling: r.h5 is not there
  std::filesystem::create_symlink("real", dir / "folder");
  const std::string out = (dir / "real" / "r.h5").string();
  const std::vector<std::string> names = {out, (dir / "link.h5").string(),
                                          (dir / "folder" / "r.h5").string(),
                                          (dir / "real" / ".." / "real" / "r.h5").string()};
  for (const std::string& first : names) {
    const OutputLock held(first, "sweep");
    EXPECT_EQ(held.path(), std::filesystem::canonical(dir / "real").string() + "/r.h5.lock");
    for (const std::string& second : names) {
      EXPECT_THROW(OutputLock(second, "sweep"), airpilot::BadInputError) << first << " " << second;
    }
  }
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.h5"));
  EXPECT_NO_THROW(OutputLock(out + "x", "run"));  // another file: another lock
}

}  // namespace
}  // namespace airpilot
