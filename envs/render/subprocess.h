// Subprocess: argv array -> posix_spawnp (no shell in between) -> a child whose stdin may be a
// pipe we write to, whose stdout/stderr land in anonymous memory files read back at Wait().
#pragma once

#include <sys/types.h>
#include <sys/uio.h>

#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

namespace airpilot::render {

struct ProcessResult {
  int exit_code = -1;    // the program's exit status; -1 when a signal ended it
  int signal = 0;        // the signal that ended it, 0 if none
  std::string out, err;  // what it wrote (stdout only when captured)

  bool ok() const { return exit_code == 0; }
  // "exit status 1" / "killed by signal 9", then the last lines of stderr.
  std::string Describe() const;
};

class Subprocess {
 public:
  // Starts argv[0] (a path, or a name looked up in PATH) with argv; stdin is a pipe when
  // `pipe_stdin` (else /dev/null), stdout is captured when `capture_stdout` (else /dev/null).
  // Throws std::invalid_argument when the program cannot be found or executed (a bad path is
  // bad input), std::runtime_error for other failures of the system calls.
  Subprocess(const std::vector<std::string>& argv, bool pipe_stdin, bool capture_stdout);
  ~Subprocess();  // a child still running is killed and reaped: nothing outlives its owner
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  // Writes all of `size` bytes to the child's stdin; false once the child closed it (EPIPE).
  // The caller must block SIGPIPE in the writing thread (see SigpipeBlocker), or a child that
  // dies mid-write would kill this process.
  bool Write(const void* data, size_t size);
  // The same for the concatenation of `count` buffers (writev; the array is modified).
  bool WriteVector(iovec* buffers, int count);
  void CloseStdin();
  // Closes stdin, waits for the child and returns its status and output.
  ProcessResult Wait();
  // Kills the child (SIGKILL) and reaps it.
  void Kill();
  // Sends SIGKILL without reaping or touching the pipe: safe while another thread is in Write(),
  // which then fails with EPIPE.
  void Signal();

  pid_t pid() const { return pid_; }
  const std::string& program() const { return program_; }

 private:
  int Reap();  // waits for the child; its wait status

  std::string program_;
  std::mutex pid_mutex_;  // pid_ is reset only under it, once the child is a zombie
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int out_fd_ = -1, err_fd_ = -1;  // memfds the child writes to
};

// Runs a program to completion, capturing stdout and stderr.
ProcessResult RunProgram(const std::vector<std::string>& argv);

// Blocks SIGPIPE in the calling thread while alive, so that writing to a pipe whose reader died
// returns EPIPE instead of killing the process; a SIGPIPE raised meanwhile is consumed on exit.
class SigpipeBlocker {
 public:
  SigpipeBlocker();
  ~SigpipeBlocker();
  SigpipeBlocker(const SigpipeBlocker&) = delete;
  SigpipeBlocker& operator=(const SigpipeBlocker&) = delete;

 private:
  bool was_blocked_ = false;
};

}  // namespace airpilot::render
