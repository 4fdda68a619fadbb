// Atomic file replacement: bytes -> <path>.tmp.<pid> (written, fsynced, read back and compared)
// -> rename over <path> -> fsync of the folder. A failure at any step (a full disk, a read-only
// folder, a kill) leaves the old <path> untouched and no temporary file behind.
#pragma once

#include <string>
#include <string_view>

namespace airpilot {

// Replaces `path` by `bytes`. Throws std::runtime_error("<path>: <what failed>: <cause>") on any
// error; the old file then stays as it was.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

// The whole content of a regular file; throws std::runtime_error naming the path and the cause,
// std::invalid_argument for a folder or a device.
std::string ReadFileBytes(const std::string& path);

}  // namespace airpilot
