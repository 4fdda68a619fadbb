#include "common/process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <stdexcept>

#include "common/errors.h"

extern char** environ;

namespace airpilot {
namespace {

std::runtime_error SystemError(const std::string& what, int error) {
  return std::runtime_error(what + ": " + std::strerror(error));
}

int MakeMemfd(const char* name) {
  const int fd = memfd_create(name, MFD_CLOEXEC);
  if (fd < 0) throw SystemError("memfd_create", errno);
  return fd;
}

std::string ReadAll(int fd) {
  std::string text;
  if (fd < 0 || lseek(fd, 0, SEEK_SET) < 0) return text;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof(buf));
    if (n > 0) {
      text.append(buf, static_cast<size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      return text;
    }
  }
}

void CloseFd(int& fd) {
  if (fd >= 0) close(fd);
  fd = -1;
}

// The last `lines` lines of `text`, for error messages that stay short.
std::string Tail(const std::string& text, int lines) {
  size_t at = text.size();
  while (at > 0 && (text[at - 1] == '\n' || text[at - 1] == ' ')) --at;
  const size_t end = at;
  for (int n = 0; at > 0; --at) {
    if (text[at - 1] == '\n' && ++n == lines) break;
  }
  return text.substr(at, end - at);
}

}  // namespace

std::string ProcessResult::Status() const {
  return signal != 0 ? "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")"
                     : "exit status " + std::to_string(exit_code);
}

std::string ProcessResult::Describe() const {
  std::string s = Status();
  const std::string tail = Tail(err, 5);
  if (!tail.empty()) s += ": " + tail;
  return s;
}

namespace {

ProcessOptions LegacyOptions(bool pipe_stdin, bool capture_stdout) {
  ProcessOptions o;
  o.in = pipe_stdin ? ProcessOptions::Stream::kPipe : ProcessOptions::Stream::kNull;
  o.out = capture_stdout ? ProcessOptions::Stream::kCapture : ProcessOptions::Stream::kNull;
  return o;
}

}  // namespace

Subprocess::Subprocess(const std::vector<std::string>& argv, bool pipe_stdin, bool capture_stdout)
    : Subprocess(argv, LegacyOptions(pipe_stdin, capture_stdout)) {}

Subprocess::Subprocess(const std::vector<std::string>& argv, const ProcessOptions& options) {
  using Stream = ProcessOptions::Stream;
  if (argv.empty() || argv[0].empty()) throw BadInputError("no program to run");
  program_ = argv[0];
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  const bool pipe_stdin = options.in == Stream::kPipe;
  int in_fds[2] = {-1, -1}, out_fds[2] = {-1, -1};
  if (options.err == Stream::kCapture) err_fd_ = MakeMemfd("stderr");
  if (options.out == Stream::kCapture) out_fd_ = MakeMemfd("stdout");
  // O_CLOEXEC everywhere: a child must hold only the ends dup2'ed to 0/1/2, or ffmpeg would never
  // see end of input while another child (or this one) kept the write end open.
  if (pipe_stdin && pipe2(in_fds, O_CLOEXEC) != 0) throw SystemError("pipe2", errno);
  if (options.out == Stream::kPipe && pipe2(out_fds, O_CLOEXEC) != 0) {
    const int e = errno;
    if (pipe_stdin) close(in_fds[0]), close(in_fds[1]);
    throw SystemError("pipe2", e);
  }

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (pipe_stdin) {
    posix_spawn_file_actions_adddup2(&actions, in_fds[0], 0);
  } else {
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  }
  if (options.out == Stream::kCapture) {
    posix_spawn_file_actions_adddup2(&actions, out_fd_, 1);
  } else if (options.out == Stream::kPipe) {
    posix_spawn_file_actions_adddup2(&actions, out_fds[1], 1);
  } else {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  }
  if (options.err == Stream::kFile) {
    posix_spawn_file_actions_addopen(&actions, 2, options.err_file.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  } else {
    posix_spawn_file_actions_adddup2(&actions, err_fd_, 2);
  }
  // The child gets default signal handling and an empty mask whatever this thread blocks.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t empty, defaults;
  sigemptyset(&empty);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigmask(&attr, &empty);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  const int rc = posix_spawnp(&pid_, program_.c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (pipe_stdin) close(in_fds[0]);
  if (out_fds[1] >= 0) close(out_fds[1]);
  if (rc != 0) {
    pid_ = -1;
    if (pipe_stdin) close(in_fds[1]);
    if (out_fds[0] >= 0) close(out_fds[0]);
    CloseFd(err_fd_);
    CloseFd(out_fd_);
    if (rc == ENOENT || rc == EACCES || rc == ENOEXEC || rc == ENOTDIR) {
      throw BadInputError("cannot run '" + program_ + "': " + std::strerror(rc) +
                          " (give a path or a program on PATH)");
    }
    throw SystemError("posix_spawnp " + program_, rc);
  }
  out_pipe_fd_ = out_fds[0];
  // Without it, a caller watching several children would see an exit only at its next timeout.
  exit_fd_ = static_cast<int>(syscall(SYS_pidfd_open, pid_, 0));
  stdin_fd_ = pipe_stdin ? in_fds[1] : -1;
  if (stdin_fd_ >= 0) {
    // A larger pipe (up to the unprivileged 1 MiB limit) means fewer wake-ups per frame; a
    // failure only costs speed.
    fcntl(stdin_fd_, F_SETPIPE_SZ, 1 << 20);
  }
}

Subprocess::~Subprocess() {
  if (pid_ > 0) Kill();
  CloseFd(stdin_fd_);
  CloseFd(out_fd_);
  CloseFd(err_fd_);
  CloseFd(out_pipe_fd_);
  CloseFd(exit_fd_);
}

bool Subprocess::Write(const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    if (stdin_fd_ < 0) return false;
    const ssize_t n = write(stdin_fd_, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;  // EPIPE: the child is gone; Wait() says why
    }
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

bool Subprocess::WriteVector(iovec* buffers, int count) {
  while (count > 0) {
    if (stdin_fd_ < 0) return false;
    const ssize_t n = writev(stdin_fd_, buffers, std::min(count, IOV_MAX));
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    // Step over what was written: whole buffers, then into a partly written one.
    size_t done = static_cast<size_t>(n);
    while (count > 0 && done >= buffers->iov_len) {
      done -= buffers->iov_len;
      ++buffers;
      --count;
    }
    if (count > 0) {
      buffers->iov_base = static_cast<char*>(buffers->iov_base) + done;
      buffers->iov_len -= done;
    }
  }
  return true;
}

void Subprocess::CloseStdin() { CloseFd(stdin_fd_); }

int Subprocess::Reap() {
  if (pid_ <= 0) return 0;
  // Wait without reaping first: until the zombie is reaped under the lock, its pid cannot be
  // reused, so a Signal() from another thread can never hit an unrelated process.
  siginfo_t info;
  while (waitid(P_PID, pid_, &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
  }
  std::lock_guard<std::mutex> lock(pid_mutex_);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return status;
}

ProcessResult Subprocess::ResultOf(int status) {
  ProcessResult result;
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  result.out = ReadAll(out_fd_);
  result.err = ReadAll(err_fd_);
  return result;
}

ProcessResult Subprocess::Wait() {
  CloseStdin();
  return ResultOf(pid_ > 0 ? Reap() : 0);
}

std::optional<ProcessResult> Subprocess::TryWait() {
  if (pid_ <= 0) return ResultOf(0);
  siginfo_t info{};
  while (waitid(P_PID, pid_, &info, WEXITED | WNOHANG | WNOWAIT) < 0) {
    if (errno != EINTR) throw SystemError("waitid", errno);
  }
  if (info.si_pid == 0) return std::nullopt;  // still running
  CloseStdin();
  return ResultOf(Reap());
}

void Subprocess::CloseStdout() { CloseFd(out_pipe_fd_); }

void Subprocess::Kill() {
  CloseStdin();
  Signal();
  Reap();
}

void Subprocess::Signal() { Signal(SIGKILL); }

void Subprocess::Signal(int signal) {
  std::lock_guard<std::mutex> lock(pid_mutex_);
  if (pid_ > 0) kill(pid_, signal);
}

ProcessResult RunProgram(const std::vector<std::string>& argv) {
  Subprocess child(argv, /*pipe_stdin=*/false, /*capture_stdout=*/true);
  return child.Wait();
}

SigpipeBlocker::SigpipeBlocker() {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  was_blocked_ = sigismember(&old, SIGPIPE) == 1;
}

SigpipeBlocker::~SigpipeBlocker() {
  if (was_blocked_) return;
  sigset_t pipe_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  // A SIGPIPE raised by a write of this thread is pending here; take it before unblocking.
  const timespec zero = {0, 0};
  while (sigtimedwait(&pipe_set, nullptr, &zero) == SIGPIPE) {
  }
  pthread_sigmask(SIG_UNBLOCK, &pipe_set, nullptr);
}

}  // namespace airpilot
