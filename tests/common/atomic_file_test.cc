// The atomic write against the real file system: the content arrives whole or not at all, and a
// write that fails (here a file-size limit, the way a full disk fails a write) leaves the old file
// and no temporary file.
#include "common/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include "common/errors.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

namespace fs = std::filesystem;

// Lowers RLIMIT_FSIZE for the test's lifetime: a write past it fails with EFBIG (SIGXFSZ, which
// would otherwise end the process, is ignored meanwhile).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limited = old_;
    limited.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limited);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, previous_);
  }

 private:
  rlimit old_{};
  void (*previous_)(int) = nullptr;
};

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicFileTest, WritesAndReplacesWholeFiles) {
  const testing::TempDir dir("atomic_file_test");
  const std::string path = (dir.path() / "f.bin").string();
  WriteFileAtomically(path, "first");
  EXPECT_EQ(ReadFileBytes(path), "first");
  // More than one read-back buffer (1 MiB), and no two buffers alike: a read-back that compared
  // each buffer with the wrong offset of what was written would refuse it.
  std::string big(3 << 20, '\0');
  uint32_t state = 12345;
  for (char& c : big) c = static_cast<char>((state = state * 1664525u + 1013904223u) >> 24);
  WriteFileAtomically(path, big);
  EXPECT_EQ(ReadFileBytes(path), big);
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"f.bin"});
}

TEST(AtomicFileTest, AFailedWriteKeepsTheOldFileAndLeavesNothingBehind) {
  const testing::TempDir dir("atomic_file_test");
  const std::string path = (dir.path() / "f.bin").string();
  WriteFileAtomically(path, "old content");
  {
    const FileSizeLimit limit(4096);
    try {
      WriteFileAtomically(path, std::string(100000, 'n'));
      FAIL() << "the write past the limit succeeded";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("f.bin"), std::string::npos) << what;
      EXPECT_NE(what.find("File too large"), std::string::npos) << what;  // the cause, from errno
      EXPECT_NE(what.find("was left as it was"), std::string::npos) << what;
    }
  }
  EXPECT_EQ(ReadFileBytes(path), "old content");
  EXPECT_EQ(Names(dir.path()), std::vector<std::string>{"f.bin"});
}

TEST(AtomicFileTest, AMissingFolderIsNamed) {
  const testing::TempDir dir("atomic_file_test");
  const std::string path = (dir.path() / "no" / "f.bin").string();
  try {
    WriteFileAtomically(path, "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos);
  }
  EXPECT_THROW(ReadFileBytes(path), std::runtime_error);
}

// A write through a symlink replaces the file the link leads to (relative to the link's folder;
// a dangling link: the file it names is created) and leaves the link a link.
TEST(AtomicFileTest, AWriteThroughASymlinkReplacesItsFileAndKeepsTheLink) {
  const testing::TempDir dir("atomic_file_test");
  fs::create_directories(dir / "data");
  WriteFileAtomically((dir / "data" / "r.h5").string(), "old");
  fs::create_symlink("data/r.h5", dir / "link.h5");
  fs::create_symlink("link.h5", dir / "link2.h5");  // a link to a link
  fs::create_symlink("data/new.h5", dir / "dangling.h5");
  EXPECT_EQ(FollowSymlinks((dir / "link2.h5").string()), (dir / "data/r.h5").string());

  WriteFileAtomically((dir / "link2.h5").string(), "new");
  WriteFileAtomically((dir / "dangling.h5").string(), "made");
  EXPECT_TRUE(fs::is_symlink(dir / "link.h5"));
  EXPECT_TRUE(fs::is_symlink(dir / "link2.h5"));
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.h5"));
  EXPECT_EQ(ReadFileBytes((dir / "data" / "r.h5").string()), "new");
  EXPECT_EQ(ReadFileBytes((dir / "data" / "new.h5").string()), "made");
  EXPECT_EQ(Names(dir / "data"), (std::vector<std::string>{"new.h5", "r.h5"}));

  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  EXPECT_THROW(WriteFileAtomically((dir / "loop_a").string(), "x"), airpilot::BadInputError);
}

// The PID of a process that has ended: one started here and reaped.
pid_t DeadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

// TempName(path) as the process `pid` of this host would name it.
std::string TempNameOf(const std::string& path, pid_t pid) {
  const std::string own = TempName(path);
  return own.substr(0, own.rfind('.') + 1) + std::to_string(pid);
}

// A kill leaves a temporary file behind; the next write of the same file removes those of ended
// processes of this host, never one of a running process, another host's or another file's.
TEST(AtomicFileTest, TheNextWriteRemovesTheTemporariesOfEndedProcessesOnly) {
  const testing::TempDir dir("atomic_file_test");
  const std::string path = (dir / "r.h5").string();
  const std::string own = TempName(path);
  ASSERT_EQ(own, path + own.substr(path.size()));
  ASSERT_EQ(own.substr(own.rfind('.') + 1), std::to_string(::getpid()));
  const std::string dead = TempNameOf(path, DeadPid());
  const std::string live = TempNameOf(path, ::getppid());  // the process that started the test
  const std::string other_host = path + ".tmp.elsewhere." + std::to_string(DeadPid());
  const std::string other_file = TempNameOf((dir / "s.h5").string(), DeadPid());
  for (const std::string& name : {dead, live, other_host, other_file}) {
    WriteFileAtomically(name, "left");
  }
  WriteFileAtomically(path, "result");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other_host));
  EXPECT_TRUE(fs::exists(other_file));
  EXPECT_EQ(ReadFileBytes(path), "result");

  // Many names at once (PNG frames): the stems the writer claims.
  const std::string frame = TempNameOf((dir / ".frame_000001.png").string(), DeadPid());
  WriteFileAtomically(frame, "left");
  RemoveDeadTemps(dir.path().string(),
                  [](std::string_view stem) { return stem.rfind(".frame_", 0) == 0; });
  EXPECT_FALSE(fs::exists(frame));
  EXPECT_TRUE(fs::exists(other_file));
  RemoveDeadTemps(own);  // this process is running: its own temporary names stay its own
  EXPECT_TRUE(fs::exists(live));
}

}  // namespace
}  // namespace airpilot
