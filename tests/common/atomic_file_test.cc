// The atomic write against the real file system: the content arrives whole or not at all, and a
// write that fails (here a file-size limit, the way a full disk fails a write) leaves the old file
// and no temporary file.
#include "common/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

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

}  // namespace
}  // namespace airpilot
