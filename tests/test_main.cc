// Shared GoogleTest entry point for every test binary: each test's shared temporary folder
// (tests/support/temp_dir.h) is removed when the test ends.
#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(new airpilot::testing::TempFolderCleaner);
  return RUN_ALL_TESTS();
}
