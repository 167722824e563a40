// Atomic replace (temp + fsync + link/rename + fsync folder), whole-file reads, temp sweeping.
#include "dodge/persist/atomic_file.hpp"

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace dodge::persist {

namespace {

std::string folderOf(const std::string& path) {
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos) {
        return ".";
    }
    return slash == 0 ? "/" : path.substr(0, slash);
}

std::string baseOf(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string osError(const std::string& what, int err) {
    return what + ": " + std::strerror(err);
}

/** fsync a folder so the names in it (renames, links) are durable. */
int syncFolder(const std::string& folder) {
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        return errno;
    }
    const int rc = ::fsync(fd) == 0 ? 0 : errno;
    ::close(fd);
    // Some filesystems cannot fsync a folder; the data itself is already synced.
    return rc == EINVAL || rc == EROFS ? 0 : rc;
}

bool writeAll(int fd, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t n = ::write(fd, bytes.data(), bytes.size());
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            return false;
        }
        bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
}

bool linkUnsupported(int err) {
    return err == EPERM || err == ENOTSUP || err == EOPNOTSUPP || err == EMLINK || err == ENOSYS ||
           err == EXDEV;
}

} // namespace

std::string backupPath(const std::string& path) {
    return path + ".bak";
}
std::string lockPath(const std::string& path) {
    return path + ".lock";
}
std::string tempPrefix(const std::string& path) {
    return path + ".tmp.";
}

namespace {

/** What kind of file `st` is, for "is a folder" / "is a named pipe (FIFO)" messages. */
std::string notRegular(const struct stat& st) {
    if (S_ISDIR(st.st_mode)) {
        return "is a folder";
    }
    if (S_ISFIFO(st.st_mode)) {
        return "is a named pipe (FIFO), not a regular file";
    }
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) {
        return "is a device, not a regular file";
    }
    if (S_ISSOCK(st.st_mode)) {
        return "is a socket, not a regular file";
    }
    return "is not a regular file";
}

/** Read `fd` to its end in chunks of up to 1 MiB, stopping (TooLarge) past `limit` bytes. */
void readChunks(int fd, std::uint64_t limit, ReadResult& r) {
    std::vector<char> chunk(std::size_t{1} << 20);
    char* buf = chunk.data();
    for (;;) {
        const ssize_t n = ::read(fd, buf, chunk.size());
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            r.status = ReadResult::Status::Error;
            r.error = std::strerror(errno);
            r.ioFailure = true;
            return;
        }
        if (n == 0) {
            return;
        }
        if (r.bytes.size() + static_cast<std::size_t>(n) > limit) {
            r.status = ReadResult::Status::TooLarge;
            r.error = "larger than the limit of " + std::to_string(limit) + " bytes";
            r.bytes.clear();
            r.bytes.shrink_to_fit();
            return;
        }
        r.bytes.append(buf, static_cast<std::size_t>(n));
    }
}

} // namespace

ReadResult readWholeFile(const std::string& path, std::uint64_t limit) {
    ReadResult r;
    // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) {
        r.status = errno == ENOENT ? ReadResult::Status::Missing : ReadResult::Status::Error;
        r.error = std::strerror(errno);
        return r;
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        r.status = ReadResult::Status::Error;
        r.error = std::strerror(errno);
        ::close(fd);
        return r;
    }
    if (!S_ISREG(st.st_mode)) {
        r.status = ReadResult::Status::Error;
        r.error = notRegular(st);
        ::close(fd);
        return r;
    }
    if (static_cast<std::uint64_t>(st.st_size) > limit) {
        r.status = ReadResult::Status::TooLarge;
        r.error = "file too large (" + std::to_string(st.st_size) + " bytes; the limit is " +
                  std::to_string(limit) + ")";
        ::close(fd);
        return r;
    }
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) {
        ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    }
    r.bytes.reserve(static_cast<std::size_t>(st.st_size));
    readChunks(fd, limit, r);
    if (r.status == ReadResult::Status::TooLarge) {
        r.error = "file too large (it grew past the limit of " + std::to_string(limit) +
                  " bytes while being read)";
    }
    ::close(fd);
    return r;
}

ReadResult readInput(const std::string& path, std::uint64_t limit) {
    if (path != "-") {
        return readWholeFile(path, limit);
    }
    ReadResult r;
    struct stat st {};
    if (::fstat(STDIN_FILENO, &st) == 0 && S_ISDIR(st.st_mode)) {
        r.status = ReadResult::Status::Error;
        r.error = "standard input is a folder";
        return r;
    }
#ifdef F_SETPIPE_SZ
    if (S_ISFIFO(st.st_mode)) {
        ::fcntl(STDIN_FILENO, F_SETPIPE_SZ, 1 << 20); // fewer, larger reads; best effort
    }
#endif
    readChunks(STDIN_FILENO, limit, r);
    return r;
}

core::Status writeFileAtomic(const std::string& path, std::string_view bytes, BackupMode backup) {
    const std::string folder = folderOf(path);
    std::string temp = tempPrefix(path) + "XXXXXX";
    const int fd = ::mkostemp(temp.data(), O_CLOEXEC);
    if (fd < 0) {
        const int err = errno;
        return core::Status::fail(osError("cannot create a temporary file in " + folder, err) +
                                  "; the previous save is untouched");
    }
    // Every failure before the final rename leaves PATH as it was.
    auto abandon = [&](const std::string& what, int err) {
        ::unlink(temp.c_str());
        return core::Status::fail(osError(what, err) + "; the previous save is untouched");
    };
    if (!writeAll(fd, bytes)) {
        const int err = errno;
        ::close(fd);
        return abandon("cannot write " + temp, err);
    }
    if (::fsync(fd) != 0) {
        const int err = errno;
        ::close(fd);
        return abandon("cannot sync " + temp, err);
    }
    if (::close(fd) != 0) {
        const int err = errno;
        return abandon("cannot close " + temp, err);
    }

    struct stat st {};
    const bool exists = ::lstat(path.c_str(), &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) {
        ::unlink(temp.c_str());
        return core::Status::fail(path + " is not a regular file; nothing was written");
    }
    const std::string bak = backupPath(path);
    bool movedAway = false; // PATH was renamed to PATH.bak (no hard links on this filesystem)
    if (backup != BackupMode::None && exists) {
        bool linked = false;
        if (backup == BackupMode::Link) {
            // link() does not replace: drop the old backup first (PATH is intact meanwhile).
            if (::unlink(bak.c_str()) != 0 && errno != ENOENT) {
                const int err = errno;
                return abandon("cannot remove the old backup " + bak, err);
            }
            linked = ::link(path.c_str(), bak.c_str()) == 0;
            const int err = errno;
            if (!linked && !linkUnsupported(err)) {
                return abandon("cannot keep the backup " + bak, err);
            }
        }
        if (!linked) {
            // rename() replaces PATH.bak atomically; PATH is then missing until the rename of the
            // temp file below, a window the loader covers by falling back to PATH.bak.
            if (::rename(path.c_str(), bak.c_str()) != 0) {
                const int err = errno;
                return abandon("cannot keep the backup " + bak, err);
            }
            movedAway = true;
        }
        if (const int err = syncFolder(folder); err != 0) {
            if (movedAway) {
                ::rename(bak.c_str(), path.c_str());
            }
            return abandon("cannot sync the folder " + folder, err);
        }
    }
    if (::rename(temp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        if (movedAway) {
            ::rename(bak.c_str(), path.c_str());
        }
        return abandon("cannot rename " + temp + " to " + path, err);
    }
    if (const int err = syncFolder(folder); err != 0) {
        // The new save is in place; only its durability across a power cut is in doubt.
        return core::Status::fail(
            osError("the new save is in place, but cannot sync the folder " + folder, err));
    }
    return {};
}

int sweepTempFiles(const std::string& path) {
    const std::string folder = folderOf(path);
    const std::string prefix = baseOf(tempPrefix(path));
    DIR* dir = ::opendir(folder.c_str());
    if (dir == nullptr) {
        return 0;
    }
    int removed = 0;
    while (const dirent* e = ::readdir(dir)) {
        const std::string_view name(e->d_name);
        // mkstemp's suffix is exactly six characters.
        if (name.size() == prefix.size() + 6 && name.substr(0, prefix.size()) == prefix) {
            const std::string full = folder + "/" + std::string(name);
            if (::unlink(full.c_str()) == 0) {
                ++removed;
            }
        }
    }
    ::closedir(dir);
    return removed;
}

} // namespace dodge::persist
