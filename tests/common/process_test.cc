// The process launcher: no shell, streams where asked, exits seen without blocking.
#include "common/process.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/errors.h"
#include "tests/support/temp_dir.h"

namespace airpilot {
namespace {

TEST(SubprocessTest, RunsWithoutAShellAndReportsStatusAndOutput) {
  // A shell would expand the `*` and the `$`; execvp hands them over as they are.
  ProcessResult r = RunProgram({"echo", "*", "$HOME"});
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.out, "* $HOME\n");
  r = RunProgram({"false"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.Describe().find("exit status 1"), std::string::npos);
  r = RunProgram({"ls", "/no/such/dir"});
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.err.find("/no/such/dir"), std::string::npos);
  EXPECT_THROW(RunProgram({"/no/such/program"}), airpilot::BadInputError);
}

TEST(SubprocessTest, WriteVectorSendsEveryBufferInOrder) {
  // More buffers than one writev takes (IOV_MAX) and more bytes than a pipe holds.
  std::vector<std::string> parts;
  std::vector<iovec> buffers;
  std::string expected;
  for (int i = 0; i < 3000; ++i) parts.push_back(std::to_string(i) + std::string(400, 'x') + "\n");
  for (std::string& p : parts) {
    buffers.push_back({p.data(), p.size()});
    expected += p;
  }
  Subprocess child({"cat"}, /*pipe_stdin=*/true, /*capture_stdout=*/true);
  ASSERT_TRUE(child.WriteVector(buffers.data(), static_cast<int>(buffers.size())));
  const ProcessResult r = child.Wait();
  EXPECT_TRUE(r.out == expected) << r.out.size() << " bytes of " << expected.size();
}

TEST(SubprocessTest, WritingToAChildThatExitedFailsInsteadOfKillingUs) {
  SigpipeBlocker no_sigpipe;
  Subprocess child({"true"}, /*pipe_stdin=*/true, /*capture_stdout=*/false);
  std::vector<uint8_t> block(4 << 20);  // more than any pipe buffer
  EXPECT_FALSE(child.Write(block.data(), block.size()));
  EXPECT_TRUE(child.Wait().ok());
}

TEST(SubprocessTest, PipedStdoutIsReadAsTheChildWritesAndStderrGoesToAFile) {
  const std::string log = (airpilot::testing::TestTempFolder() / "stderr.log").string();
  ProcessOptions o;
  o.out = ProcessOptions::Stream::kPipe;
  o.err = ProcessOptions::Stream::kFile;
  o.err_file = log;
  Subprocess child({"sh", "-c", "echo progress 1; echo oops >&2; exit 3"}, o);
  ASSERT_GE(child.stdout_fd(), 0);
  std::string out;
  char buffer[256];
  for (ssize_t n; (n = read(child.stdout_fd(), buffer, sizeof(buffer))) > 0;) out.append(buffer, n);
  EXPECT_EQ(out, "progress 1\n");
  const ProcessResult r = child.Wait();
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.Status(), "exit status 3");
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "oops\n");
  std::filesystem::remove(log);
}

TEST(SubprocessTest, TryWaitNeverBlocksAndTheExitFdSignalsTheExit) {
  Subprocess child({"sleep", "30"}, ProcessOptions{});
  EXPECT_FALSE(child.TryWait().has_value());
  ASSERT_GE(child.exit_fd(), 0) << "this kernel has no pidfd_open";
  pollfd p{child.exit_fd(), POLLIN, 0};
  EXPECT_EQ(poll(&p, 1, 0), 0);  // running: not readable
  child.Signal(SIGTERM);
  EXPECT_EQ(poll(&p, 1, 10000), 1);
  std::optional<ProcessResult> r;
  while (!(r = child.TryWait())) {
  }
  EXPECT_EQ(r->signal, SIGTERM);
  EXPECT_EQ(r->Status(), "killed by signal 15 (Terminated)");
}

TEST(SubprocessTest, ARunningChildDiesWithItsOwner) {
  pid_t pid;
  {
    Subprocess child({"sleep", "30"}, ProcessOptions{});
    pid = child.pid();
  }
  EXPECT_NE(kill(pid, 0), 0);  // killed and reaped: the pid is gone
}

}  // namespace
}  // namespace airpilot
