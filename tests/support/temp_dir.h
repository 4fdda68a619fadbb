// Per-test temporary folders under the system's temporary folder, named after the process and the
// test (parallel ctest runs do not meet) and removed with everything in them when the test ends:
// tests leave nothing behind in /tmp.
//   TempDir: a folder a test or fixture owns, created empty and removed when it goes out of scope.
//   TestTempFolder(): the current test's shared folder for helpers that write files on its behalf
//     (WriteTemp, TestDir); created on first use, removed by TempFolderCleaner (test_main.cc
//     installs it in every test binary) when the test ends.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace airpilot::testing {

// <tmp>/<prefix>_<pid>_<suite>_<test>: the name a test's folders get.
inline std::filesystem::path TestTempPath(const std::string& prefix,
                                          const ::testing::TestInfo& info) {
  return std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" +
                                                   info.test_suite_name() + "_" + info.name());
}

inline std::filesystem::path TestTempPath(const std::string& prefix) {
  return TestTempPath(prefix, *::testing::UnitTest::GetInstance()->current_test_info());
}

class TempDir {
 public:
  explicit TempDir(const std::string& prefix) : path_(TestTempPath(prefix)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// The current test's shared folder (created when first asked for).
inline std::filesystem::path TestTempFolder() {
  const std::filesystem::path path = TestTempPath("airpilot_test");
  std::filesystem::create_directories(path);
  return path;
}

// Removes the test's shared folder when the test ends, passed or failed.
class TempFolderCleaner : public ::testing::EmptyTestEventListener {
 public:
  void OnTestEnd(const ::testing::TestInfo& info) override {
    std::error_code ec;
    std::filesystem::remove_all(TestTempPath("airpilot_test", info), ec);
  }
};

}  // namespace airpilot::testing
