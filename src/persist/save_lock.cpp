// SaveLock: flock(2) on PATH.lock with the holder's pid inside.
#include "dodge/persist/save_lock.hpp"

#include "dodge/persist/atomic_file.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace dodge::persist {

namespace {

/** The pid written by the holder, or 0 when unreadable (it may not have written it yet). */
long readPid(int fd) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    if (n <= 0) {
        return 0;
    }
    long pid = 0;
    const auto res = std::from_chars(buf, buf + n, pid);
    return res.ec == std::errc() && pid > 0 ? pid : 0;
}

} // namespace

std::variant<SaveLock, SaveError> SaveLock::acquire(const std::string& savePath) {
    const std::string path = lockPath(savePath);
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
        return SaveError{SaveProblem::Io,
                         savePath,
                         "cannot create the lock file " + path + ": " + std::strerror(errno),
                         "Pick a writable file with --save PATH."};
    }
    int rc = 0;
    do {
        rc = ::flock(fd, LOCK_EX | LOCK_NB);
    } while (rc != 0 && errno == EINTR);
    if (rc != 0) {
        const int err = errno;
        if (err == EWOULDBLOCK) {
            const long pid = readPid(fd);
            ::close(fd);
            return SaveError{SaveProblem::InUse,
                             savePath,
                             "in use by another dodgeball (pid " +
                                 (pid > 0 ? std::to_string(pid) : std::string("unknown")) + ")",
                             "Quit that game first, or pick another file with --save PATH."};
        }
        ::close(fd);
        return SaveError{SaveProblem::Io,
                         savePath,
                         "cannot lock " + path + ": " + std::strerror(err),
                         "Pick another file with --save PATH."};
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    // Best effort: the pid only improves the other game's message.
    if (::ftruncate(fd, 0) == 0) {
        [[maybe_unused]] const ssize_t n = ::pwrite(fd, pid.data(), pid.size(), 0);
    }
    return SaveLock(fd);
}

SaveLock::SaveLock(SaveLock&& other) noexcept : fd_(other.fd_) {
    other.fd_ = -1;
}

SaveLock& SaveLock::operator=(SaveLock&& other) noexcept {
    if (this != &other) {
        release();
        fd_ = other.fd_;
        other.fd_ = -1;
    }
    return *this;
}

SaveLock::~SaveLock() {
    release();
}

void SaveLock::release() {
    if (fd_ >= 0) {
        ::flock(fd_, LOCK_UN);
        ::close(fd_);
        fd_ = -1;
    }
}

} // namespace dodge::persist
