/** Crash-safe file replacement with a kept backup, whole-file reads, and temp-file sweeping. */
#pragma once

#include "dodge/core/result.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dodge::persist {

/** PATH.bak: the previous good save. */
std::string backupPath(const std::string& path);
/** PATH.lock: the file flock(2) is held on (see SaveLock). */
std::string lockPath(const std::string& path);
/** The prefix of this save's temporary files, "PATH.tmp." (followed by mkstemp's 6 chars). */
std::string tempPrefix(const std::string& path);

/** The outcome of reading a whole file. */
struct [[nodiscard]] ReadResult {
    enum class Status { Ok, Missing, Error, TooLarge };
    Status status = Status::Ok;
    std::string bytes;
    std::string error; ///< what went wrong ("is a folder", strerror text, ...)
    bool ioFailure =
        false; ///< read(2) itself failed mid-file (EIO...): an I/O error, not bad input
};

/**
 * Read all of `path`, a regular file, in bounded chunks: at most `limit` bytes (a larger file is
 * TooLarge "file too large ..."). Opened with O_NONBLOCK and checked with fstat before reading, so
 * a folder, a named pipe, a device or a socket is an Error ("is a named pipe (FIFO), not a
 * regular file") at once, never a wait.
 */
ReadResult readWholeFile(const std::string& path, std::uint64_t limit);
/** readWholeFile(), or for "-" standard input (a pipe is fine there), read to its end in chunks
 *  and stopped past `limit` bytes (TooLarge). */
ReadResult readInput(const std::string& path, std::uint64_t limit);

/** How writeFileAtomic() keeps the previous file. */
enum class BackupMode {
    None,   ///< no backup
    Link,   ///< hard link PATH to PATH.bak, or Rename where the filesystem has no hard links
    Rename, ///< always rename PATH to PATH.bak (the fallback, forced: for tests)
};

/**
 * Replace `path` by `bytes` so that at every instant a complete file is at `path` or, in one
 * short window of the fallback below, at PATH.bak:
 *   1. write a unique temp file PATH.tmp.XXXXXX (mkstemp) in the same folder, fsync it;
 *   2. if `path` exists and `backup` is not None: drop the old PATH.bak and hard-link PATH to
 * PATH.bak (where links are not supported: rename PATH to PATH.bak, leaving PATH briefly missing,
 *      which the loader covers by falling back to PATH.bak); fsync the folder;
 *   3. rename the temp file over `path`; fsync the folder.
 * Any failure before step 3 removes the temp file and leaves `path` as it was. Returns the error
 * ("writing PATH.tmp.ab12cd: No space left on device"), or success.
 */
[[nodiscard]] core::Status writeFileAtomic(const std::string& path,
                                           std::string_view bytes,
                                           BackupMode backup = BackupMode::Link);

/**
 * Remove PATH.tmp.* left by writers that died mid-write. Only safe while holding the save's lock
 * (no live writer then). Returns how many were removed.
 */
int sweepTempFiles(const std::string& path);

} // namespace dodge::persist
