// Runs the built airpilot command (or any shell command) as a user would and captures its exit
// code and output (stdout and stderr together): the CLI tests' one way to call the binary.
#pragma once

#include <array>
#include <cstdio>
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

}  // namespace airpilot::testing
