// Subprocess: argv array -> posix_spawnp (no shell in between) -> a child whose stdin may be a
// pipe we write to, whose stdout may be captured, piped to us or discarded, and whose stderr is
// captured or written to a log file -> its exit status, seen without polling through a pidfd.
// The one process launcher: the MP4 writer (ffmpeg) and the sweep scheduler (child runs) use it.
#pragma once

#include <sys/types.h>
#include <sys/uio.h>

#include <cstddef>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "common/errors.h"

namespace airpilot {

// Where a child's standard streams go.
struct ProcessOptions {
  enum class Stream { kNull, kPipe, kCapture, kFile };
  Stream in = Stream::kNull;      // kNull or kPipe (Write() feeds it)
  Stream out = Stream::kNull;     // kNull, kCapture (ProcessResult::out) or kPipe (stdout_fd())
  Stream err = Stream::kCapture;  // kCapture (ProcessResult::err) or kFile (err_file)
  std::string err_file;           // created or truncated, for Stream::kFile
};

struct ProcessResult {
  int exit_code = -1;    // the program's exit status; -1 when a signal ended it
  int signal = 0;        // the signal that ended it, 0 if none
  std::string out, err;  // what it wrote (stdout only when captured)

  bool ok() const { return exit_code == 0; }
  // "exit status 1" / "killed by signal 9 (Killed)".
  std::string Status() const;
  // Status(), then the last lines of stderr.
  std::string Describe() const;
};

class Subprocess {
 public:
  // Starts argv[0] (a path, or a name looked up in PATH) with argv; stdin is a pipe when
  // `pipe_stdin` (else /dev/null), stdout is captured when `capture_stdout` (else /dev/null).
  // Throws BadInputError when the program cannot be found or executed (a bad path is
  // bad input), std::runtime_error for other failures of the system calls.
  Subprocess(const std::vector<std::string>& argv, bool pipe_stdin, bool capture_stdout);
  // The same with every stream chosen (see ProcessOptions).
  Subprocess(const std::vector<std::string>& argv, const ProcessOptions& options);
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
  // The status if the child has exited (reaping it), nothing while it runs; never blocks.
  std::optional<ProcessResult> TryWait();
  // Kills the child (SIGKILL) and reaps it.
  void Kill();
  // Sends SIGKILL without reaping or touching the pipe: safe while another thread is in Write(),
  // which then fails with EPIPE.
  void Signal();
  // Sends `signal` (e.g. SIGTERM, to ask for a clean stop) if the child has not been reaped.
  void Signal(int signal);

  pid_t pid() const { return pid_; }
  // The read end of the child's stdout (Stream::kPipe), or -1; owned by this object.
  int stdout_fd() const { return out_pipe_fd_; }
  void CloseStdout();
  // A pidfd that polls readable once the child has exited, or -1 where the kernel has none.
  int exit_fd() const { return exit_fd_; }
  const std::string& program() const { return program_; }

 private:
  int Reap();  // waits for the child; its wait status
  ProcessResult ResultOf(int status);

  std::string program_;
  std::mutex pid_mutex_;  // pid_ is reset only under it, once the child is a zombie
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  int out_fd_ = -1, err_fd_ = -1;  // memfds the child writes to (when captured)
  int out_pipe_fd_ = -1;           // stdout's read end (Stream::kPipe)
  int exit_fd_ = -1;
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

}  // namespace airpilot
