/** SaveLock: one game per save, by flock(2) on PATH.lock, held for the whole session. */
#pragma once

#include "dodge/persist/save_error.hpp"

#include <optional>
#include <string>
#include <variant>

namespace dodge::persist {

/**
 * An exclusive, non-blocking flock(2) on PATH.lock, which holds the owner's pid as text (for the
 * message the second game gets). flock locks belong to the open file description, so the kernel
 * drops the lock when the holder exits or crashes: a stale lock file is harmless and is never
 * deleted (deleting it would let two games lock two different files of the same name). A second
 * open() of the same lock file conflicts even within one process.
 */
class SaveLock {
public:
    /** The lock, or SaveProblem::InUse ("PATH is in use by another dodgeball (pid N)") / Io. */
    static std::variant<SaveLock, SaveError> acquire(const std::string& savePath);

    SaveLock(SaveLock&& other) noexcept;
    SaveLock& operator=(SaveLock&& other) noexcept;
    SaveLock(const SaveLock&) = delete;
    SaveLock& operator=(const SaveLock&) = delete;
    ~SaveLock();

    /** Unlock now (the destructor does it too). */
    void release();
    bool held() const { return fd_ >= 0; }

private:
    explicit SaveLock(int fd) : fd_(fd) {}
    int fd_ = -1;
};

} // namespace dodge::persist
