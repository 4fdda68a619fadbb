// Runs the built airpilot command (or any shell command) as a user would and captures its exit
// code and output (stdout and stderr together): the CLI tests' one way to call the binary, and
// their one check of bad input (exit code 2 and every part of the message).
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <initializer_list>
#include <string>

namespace airpilot::testing {

struct CommandRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

inline CommandRun Sh(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

inline CommandRun Airpilot(const std::string& args) {
  return Sh(std::string(AIRPILOT_BINARY_DIR) + "/bin/airpilot " + args);
}

// `airpilot args` exits 2 with every part in its output; returns the run for further checks.
inline CommandRun ExpectBadInput(const std::string& args,
                                 std::initializer_list<std::string> parts) {
  const CommandRun r = Airpilot(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  for (const std::string& part : parts) {
    EXPECT_NE(r.output.find(part), std::string::npos) << args << ": no '" << part << "' in\n"
                                                      << r.output;
  }
  return r;
}

}  // namespace airpilot::testing
