// Atomic file replacement: bytes -> <target>.tmp.<host>.<pid> (written, fsynced, read back and
// compared) -> rename over <target> -> fsync of the folder, where <target> is <path> or, for a
// symlink, the file it leads to (the link stays a link). A failure at any step (a full disk, a
// read-only folder) leaves the old file untouched and no temporary file behind; one that a kill
// leaves is removed by the next write of the same file.
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "common/errors.h"

namespace airpilot {

// Replaces `path` (the file a symlink there leads to) by `bytes`. Throws
// std::runtime_error("<path>: <what failed>: <cause>") on any error; the old file then stays as it
// was.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

// The whole content of a regular file; throws std::runtime_error naming the path and the cause,
// BadInputError for a folder or a device.
std::string ReadFileBytes(const std::string& path);

// The file a write to `path` lands on: `path` itself unless it is a symbolic link, else where its
// links lead (a relative target from the link's folder; a dangling link: the path it names).
// Throws BadInputError for a loop of links.
std::string FollowSymlinks(const std::string& path);

// "<path>.tmp.<host>.<pid>": the temporary name this process writes `path` under before renaming
// it into place. Host and PID say whose it is, so a later run can tell a leftover (its process
// gone) from a write in progress.
std::string TempName(const std::string& path);

// Removes the temporary files of `path` (TempName's of any process) that processes of this host
// left when they ended without cleaning up (SIGKILL): never one of a process still running, nor
// one of another host (a shared folder). Best effort: a leftover that cannot be removed stays.
void RemoveDeadTemps(const std::string& path);

// The same for the temporary files in `folder` whose stem (the name before ".tmp.<host>.<pid>")
// `ours` accepts: a writer of many names (PNG frames) clears all of its own at once.
void RemoveDeadTemps(const std::string& folder, const std::function<bool(std::string_view)>& ours);

}  // namespace airpilot
