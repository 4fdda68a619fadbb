// OutputLock: one writer per output file. flock on "<file>.lock" (which holds the holder's PID)
// for the lock's lifetime, <file> being the output resolved (symlinks followed, the folder made
// canonical: a link to a file and the file share one lock); a second command on the same file is
// refused naming that PID. The kernel drops the lock when its holder dies, so a killed command
// never leaves it held.
#pragma once

#include <string>

#include "common/errors.h"

namespace airpilot {

class OutputLock {
 public:
  // Throws BadInputError (bad input: exit 2) when another process holds the lock,
  // naming it and its PID; std::runtime_error when the lock file cannot be made.
  OutputLock(const std::string& output, const std::string& command);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::string& path() const { return path_; }
  // Lets a program this process execs (the SB3 learner) inherit the lock and hold it until it
  // ends (the lock file then stays behind, unheld).
  void KeepAcrossExec();

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace airpilot
