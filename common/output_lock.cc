#include "common/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace airpilot {
namespace {

std::string ReadHolder(int fd) {
  char text[128] = {0};
  const ssize_t n = ::pread(fd, text, sizeof(text) - 1, 0);
  std::string holder = n > 0 ? std::string(text, static_cast<size_t>(n)) : "";
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
  return holder.empty() ? "an unknown process" : holder;
}

bool SameFile(int fd, const std::string& path) {
  struct stat open_file {
  }, named{};
  return ::fstat(fd, &open_file) == 0 && ::stat(path.c_str(), &named) == 0 &&
         open_file.st_dev == named.st_dev && open_file.st_ino == named.st_ino;
}

// The lock of the file a write to `output` lands on (its symlinks followed, its folder's too), so
// that two spellings of one file, a link among them, share one lock.
std::string LockPath(const std::string& output) {
  namespace fs = std::filesystem;
  const fs::path target(FollowSymlinks(output));
  std::error_code ec;
  const fs::path folder = fs::weakly_canonical(fs::absolute(target, ec).parent_path(), ec);
  if (ec) return target.string() + ".lock";
  return (folder / target.filename()).string() + ".lock";
}

}  // namespace

OutputLock::OutputLock(const std::string& output, const std::string& command) {
  if (output.empty()) throw BadInputError("the output path (--out) is empty");
  path_ = LockPath(output);
  // The holder removes the file when it ends: a lock taken on a file that was removed (or
  // replaced) meanwhile is not the lock; take it again on the file now under the name.
  for (;;) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      const int error = errno;
      if (error == ENOENT || error == ENOTDIR) {  // where the output would go is no folder
        const std::string folder = std::filesystem::absolute(output).parent_path().string();
        throw BadInputError(output + ": no such folder " + folder);
      }
      throw std::runtime_error(path_ + ": cannot create the lock file: " + std::strerror(error));
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string holder = ReadHolder(fd_);
      ::close(fd_);
      fd_ = -1;
      if (error == EWOULDBLOCK) {
        throw BadInputError(output + " is being written by " + holder + " (its lock: " + path_ +
                            "); wait for it to end, or choose another output");
      }
      throw std::runtime_error(path_ + ": cannot lock: " + std::strerror(error));
    }
    if (SameFile(fd_, path_)) break;
    ::close(fd_);
  }
  const std::string holder = "airpilot " + command + " (PID " + std::to_string(::getpid()) + ")\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, holder.data(), holder.size(), 0) < 0) {
    // Only the message of a refused second writer would lack the PID: the lock itself holds.
  }
}

void OutputLock::KeepAcrossExec() {
  const int flags = ::fcntl(fd_, F_GETFD);
  if (flags >= 0) ::fcntl(fd_, F_SETFD, flags & ~FD_CLOEXEC);
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still locked: a waiter then retries on a fresh file
  ::close(fd_);
}

}  // namespace airpilot
