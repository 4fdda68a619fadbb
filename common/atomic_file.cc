#include "common/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "common/errors.h"

namespace airpilot {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what, int error) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(error));
}

// Owns a file descriptor; close errors are reported by Close(), ignored by the destructor.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  int Close() {
    const int rc = ::close(fd_);
    fd_ = -1;
    return rc;
  }

 private:
  int fd_;
};

void WriteAll(int fd, std::string_view bytes, const std::string& tmp) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Fail(tmp, "cannot write", errno);
    done += static_cast<size_t>(n);
  }
}

// What the file system holds now equals what we wrote (a short write or a lost page shows here).
void VerifyContent(const std::string& tmp, std::string_view bytes) {
  Fd fd(::open(tmp.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) Fail(tmp, "cannot reopen to verify", errno);
  std::string buffer(std::min<size_t>(bytes.size(), size_t{1} << 20), '\0');
  size_t done = 0;
  for (;;) {
    const ssize_t n = ::read(fd.get(), buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Fail(tmp, "cannot read back", errno);
    if (n == 0) break;
    if (done + n > bytes.size() || std::memcmp(buffer.data(), bytes.data() + done, n) != 0) {
      throw std::runtime_error(tmp + ": the file read back differs from what was written");
    }
    done += static_cast<size_t>(n);
  }
  if (done != bytes.size()) {
    throw std::runtime_error(tmp + ": the file read back is shorter than what was written");
  }
}

// The rename is durable only once the folder's entry is on disk.
void SyncFolder(const std::string& path) {
  std::string folder = std::filesystem::path(path).parent_path().string();
  if (folder.empty()) folder = ".";
  Fd fd(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) Fail(folder, "cannot open the folder to sync it", errno);
  if (::fsync(fd.get()) != 0 && errno != EINVAL) Fail(folder, "cannot sync the folder", errno);
}

// This host's name as it goes into temporary names: no '/' nor other surprises.
const std::string& HostTag() {
  static const std::string tag = [] {
    char name[256] = {0};
    if (::gethostname(name, sizeof(name) - 1) != 0 || name[0] == '\0') return std::string("host");
    std::string text(name);
    for (char& c : text) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '.') c = '_';
    }
    return text;
  }();
  return tag;
}

// The PID at the end of a temporary name of this host, or -1 when `name` is none ("<stem>.tmp.
// <host>.<digits>"); *stem is then what precedes ".tmp.".
long OwnPidOf(std::string_view name, std::string_view* stem) {
  const size_t dot = name.rfind('.');
  if (dot == std::string_view::npos || dot + 1 == name.size() || name.size() - dot - 1 > 9) {
    return -1;
  }
  long pid = 0;
  for (char c : name.substr(dot + 1)) {
    if (c < '0' || c > '9') return -1;
    pid = pid * 10 + (c - '0');
  }
  const std::string middle = ".tmp." + HostTag();
  const std::string_view rest = name.substr(0, dot);
  if (pid <= 0 || rest.size() < middle.size() ||
      rest.substr(rest.size() - middle.size()) != middle) {
    return -1;
  }
  *stem = rest.substr(0, rest.size() - middle.size());
  return pid;
}

bool Running(long pid) { return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM; }

}  // namespace

std::string FollowSymlinks(const std::string& path) {
  namespace fs = std::filesystem;
  fs::path at(path);
  for (int links = 0;; ++links) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(at, ec))) return at.string();
    if (links == 40) throw BadInputError(path + ": a loop of symbolic links");
    const fs::path target = fs::read_symlink(at, ec);
    if (ec) return at.string();  // unreadable: the name itself, as the open then fails
    at = target.is_absolute() ? target : at.parent_path() / target;
  }
}

std::string TempName(const std::string& path) {
  return path + ".tmp." + HostTag() + "." + std::to_string(::getpid());
}

void RemoveDeadTemps(const std::string& folder, const std::function<bool(std::string_view)>& ours) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::directory_iterator it(folder.empty() ? "." : folder, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::string_view stem;
    const long pid = OwnPidOf(name, &stem);
    if (pid > 0 && ours(stem) && !Running(pid)) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}

void RemoveDeadTemps(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string name = p.filename().string();
  RemoveDeadTemps(p.parent_path().string(), [&](std::string_view stem) { return stem == name; });
}

void WriteFileAtomically(const std::string& path, std::string_view bytes) {
  const std::string target = FollowSymlinks(path);  // a link stays a link: its file is replaced
  RemoveDeadTemps(target);
  const std::string tmp = TempName(target);
  try {
    Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0) Fail(tmp, "cannot create", errno);
    WriteAll(fd.get(), bytes, tmp);
    if (::fsync(fd.get()) != 0) Fail(tmp, "cannot sync to disk", errno);
    if (fd.Close() != 0) Fail(tmp, "cannot close", errno);
    VerifyContent(tmp, bytes);
    if (::rename(tmp.c_str(), target.c_str()) != 0) Fail(path, "cannot rename into place", errno);
  } catch (const std::runtime_error& e) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(std::string(e.what()) + " (" + path + " was left as it was)");
  }
  SyncFolder(target);
}

std::string ReadFileBytes(const std::string& path) {
  // O_NONBLOCK: a FIFO opens at once (to be refused below) instead of waiting for a writer.
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK));
  if (fd.get() < 0) Fail(path, "cannot open", errno);
  // A folder, a device (/dev/zero never ends) or a pipe is no file to read whole: bad input.
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) Fail(path, "cannot stat", errno);
  if (!S_ISREG(info.st_mode)) {
    throw BadInputError(path + " is not a regular file (a folder or a device)");
  }
  std::string bytes;
  bytes.reserve(static_cast<size_t>(info.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Fail(path, "cannot read", errno);
    if (n == 0) return bytes;
    bytes.append(buffer, static_cast<size_t>(n));
  }
}

}  // namespace airpilot
