#include "experiments/hdf5/h5_damage.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <exception>

#include "experiments/hdf5/h5.h"
#include "experiments/hdf5/h5_detail.h"
#include "experiments/hdf5/h5_image.h"
#include "experiments/hdf5/h5_tree.h"

namespace airpilot::h5 {
namespace {

// Where a file whose seal is broken is damaged, as far as HDF5's own checksums tell.
std::string LocateDamage(const std::string& path, std::string bytes) {
  try {
    Handle id = OpenBytes(path, std::move(bytes), H5F_ACC_RDONLY);
    Handle g(Check(H5Gopen2(id.get(), "/", H5P_DEFAULT), "cannot open / of " + path));
    VerifyTree(Group(std::move(g), path, "/"));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "every dataset and attribute still reads back and passes its own checksum, so the "
         "damage is in a text or in unused space";
}

}  // namespace

// LocateDamage in a child process: HDF5 trusts the lengths in its (unchecksummed) global heap,
// so walking damaged bytes can crash it; the child's crash then only means "not located".
std::string LocateDamageInChild(const std::string& path, std::string bytes) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return "the damaged object could not be located";
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(fds[0]);
    const std::string where = LocateDamage(path, std::move(bytes));
    [[maybe_unused]] const ssize_t n = ::write(fds[1], where.data(), where.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string where;
  if (child > 0) {
    // A bounded wait: a child stuck on a lock another thread held at the fork is killed.
    char buffer[4096];
    for (;;) {
      pollfd fd{fds[0], POLLIN, 0};
      if (::poll(&fd, 1, 10000) <= 0) {
        ::kill(child, SIGKILL);
        break;
      }
      const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      where.append(buffer, static_cast<size_t>(n));
    }
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) where.clear();
  }
  ::close(fds[0]);
  return where.empty() ? "the damage is in HDF5's own structure or a text, where HDF5 keeps no "
                         "checksum of its own"
                       : where;
}

}  // namespace airpilot::h5
