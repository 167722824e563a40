// The external bot's process: posix_spawn in its own process group, line I/O over pipes.
#include "dodge/control/bot_process.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <optional>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace dodge::control {

namespace {

using Clock = std::chrono::steady_clock;

/** An fd number above 2 with close-on-exec (so a spawn never hands it to another child). */
int highCloexec(int fd) {
    if (fd < 0 || fd > 2) {
        return fd;
    }
    const int moved = fcntl(fd, F_DUPFD_CLOEXEC, 3);
    close(fd);
    return moved;
}

void closeFd(int& fd) {
    if (fd >= 0) {
        close(fd);
        fd = -1;
    }
}

/** Milliseconds left until `deadline` for poll (rounded up; at least 0). */
int msLeft(Clock::time_point deadline) {
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) {
        return 0;
    }
    return static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(left).count());
}

Clock::time_point deadlineIn(double seconds) {
    return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(std::max(0.0, seconds)));
}

/**
 * SIGPIPE is blocked in a thread from the first line a BotProcess writes there until the last
 * such BotProcess of the thread stops: a write to a bot that is gone then fails with EPIPE
 * instead of killing the game, at no cost per line (a block around each write made two of the
 * game's five system calls per tick). A SIGPIPE that a write of ours raised is
 * discarded at once; one raised by anything else stays pending and is delivered when the block
 * ends, as it would have been without us.
 */
struct PipeBlock {
    int users = 0;
    bool wasBlocked = false;
};
thread_local PipeBlock tlsPipeBlock;

sigset_t sigpipeSet() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGPIPE);
    return set;
}

void blockSigpipeHere() {
    if (tlsPipeBlock.users++ == 0) {
        const sigset_t set = sigpipeSet();
        sigset_t old;
        pthread_sigmask(SIG_BLOCK, &set, &old);
        tlsPipeBlock.wasBlocked = sigismember(&old, SIGPIPE) == 1;
    }
}

void unblockSigpipeHere() {
    if (tlsPipeBlock.users > 0 && --tlsPipeBlock.users == 0 && !tlsPipeBlock.wasBlocked) {
        const sigset_t set = sigpipeSet();
        pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
    }
}

/** Takes the SIGPIPE a failed write of ours left pending on this thread. */
void discardSigpipe() {
    const sigset_t set = sigpipeSet();
    const timespec zero{};
    while (sigtimedwait(&set, nullptr, &zero) == -1 && errno == EINTR) {
    }
}

/** For a write from another thread than the one a BotProcess blocked SIGPIPE in: blocks it
 *  for the call, like the per-thread block (two system calls more). */
class ScopedPipeBlock {
public:
    ScopedPipeBlock() { blockSigpipeHere(); }
    ~ScopedPipeBlock() { unblockSigpipeHere(); }
    ScopedPipeBlock(const ScopedPipeBlock&) = delete;
    ScopedPipeBlock& operator=(const ScopedPipeBlock&) = delete;
};

} // namespace

core::Result<std::unique_ptr<BotProcess>> BotProcess::start(const std::string& command,
                                                            const std::string& logPath) {
    std::unique_ptr<BotProcess> p(new BotProcess());
    p->logPath_ = logPath;
    int in[2] = {-1, -1};  // the child's stdin: we write in[1]
    int out[2] = {-1, -1}; // the child's stdout: we read out[0]
    if (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0) {
        const core::Status failed =
            core::Status::fail(std::string("cannot create a pipe: ") + std::strerror(errno));
        closeFd(in[0]);
        closeFd(in[1]);
        return failed;
    }
    for (int* fd : {&in[0], &in[1], &out[0], &out[1]}) {
        *fd = highCloexec(*fd);
    }
    int log = open(logPath.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log < 0) {
        const core::Status failed = core::Status::fail("cannot open the bot log '" + logPath +
                                                       "': " + std::strerror(errno));
        for (int* fd : {&in[0], &in[1], &out[0], &out[1]}) {
            closeFd(*fd);
        }
        return failed;
    }
    log = highCloexec(log);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, in[0], 0); // dup2 clears close-on-exec
    posix_spawn_file_actions_adddup2(&actions, out[1], 1);
    posix_spawn_file_actions_adddup2(&actions, log, 2);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setpgroup(&attr, 0); // its own process group, ended as a whole
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    sigset_t defaults;
    sigemptyset(&defaults);
    for (int s : {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
        sigaddset(&defaults, s);
    }
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(
        &attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::string shell = "/bin/sh";
    std::string dashC = "-c";
    std::string cmd = command;
    char* argv[] = {shell.data(), dashC.data(), cmd.data(), nullptr};
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, "/bin/sh", &actions, &attr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    closeFd(in[0]);
    closeFd(out[1]);
    closeFd(log);
    if (rc != 0) {
        closeFd(in[1]);
        closeFd(out[0]);
        return core::Status::fail(std::string("cannot start /bin/sh: ") + std::strerror(rc));
    }
    p->pid_ = pid;
    p->toChild_ = in[1];
    p->fromChild_ = out[0];
    fcntl(p->toChild_, F_SETFL, fcntl(p->toChild_, F_GETFL) | O_NONBLOCK);
    fcntl(p->fromChild_, F_SETFL, fcntl(p->fromChild_, F_GETFL) | O_NONBLOCK);
    return p;
}

BotProcess::~BotProcess() {
    stop();
}

BotProcess::Status BotProcess::writeLine(std::string_view line, double timeoutSeconds) {
    if (toChild_ < 0) {
        return Status::Closed;
    }
    // SIGPIPE stays blocked in this thread while we live (see PipeBlock); a write from another
    // thread blocks it for the call.
    std::optional<ScopedPipeBlock> elsewhere;
    if (!pipeBlocked_) {
        blockSigpipeHere();
        pipeBlocked_ = true;
        pipeBlockThread_ = std::this_thread::get_id();
    } else if (pipeBlockThread_ != std::this_thread::get_id()) {
        elsewhere.emplace();
    }
    // The line and its newline in one write (one system call per message), from a reused buffer.
    out_.assign(line);
    out_.push_back('\n');
    std::optional<Clock::time_point> deadline; // set when the pipe is first full
    std::size_t done = 0;
    while (done < out_.size()) {
        const ssize_t n = ::write(toChild_, out_.data() + done, out_.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
            continue;
        }
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n < 0 && errno == EPIPE) {
            discardSigpipe();
            return Status::Closed;
        }
        if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
            return Status::Error;
        }
        if (!deadline) {
            deadline = deadlineIn(timeoutSeconds);
        }
        pollfd pfd{toChild_, POLLOUT, 0};
        const int ready = poll(&pfd, 1, msLeft(*deadline));
        if (ready == 0) {
            return Status::Timeout;
        }
        if (ready < 0 && errno != EINTR) {
            return Status::Error;
        }
    }
    return Status::Ok;
}

int BotProcess::spinOnThisMachine(int micros) {
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    if (sched_getaffinity(0, sizeof cpus, &cpus) != 0) {
        return 0;
    }
    return CPU_COUNT(&cpus) > 1 ? std::max(0, micros) : 0;
}

BotProcess::Status BotProcess::readLine(std::string& line, double timeoutSeconds) {
    const auto start = Clock::now();
    const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(std::max(0.0, timeoutSeconds)));
    // Spin at most once per line, and only while spins find the answer (SpinPolicy).
    bool mayspin = spinMicros_ > 0 && spinPolicy_.shouldSpin();
    char chunk[8192];
    for (;;) {
        const std::size_t nl = buffer_.find('\n', scanned_);
        if (nl != std::string::npos) {
            line.assign(buffer_, 0, nl);
            if (!line.empty() && line.back() == '\r') {
                line.pop_back();
            }
            buffer_.erase(0, nl + 1);
            scanned_ = 0;
            return line.size() > kMaxLine ? Status::TooLong : Status::Ok;
        }
        scanned_ = buffer_.size();
        if (buffer_.size() > kMaxLine) {
            return Status::TooLong;
        }
        if (fromChild_ < 0) {
            return Status::Closed;
        }
        ssize_t n = -1;
        if (mayspin) {
            // Non-blocking reads until the answer is there or the spin is over.
            mayspin = false;
            const auto until = std::min(deadline, start + std::chrono::microseconds(spinMicros_));
            // A gap between two reads much longer than a read means we were descheduled while
            // spinning: the bot most likely ran on our CPU, where a spin only delays it. Such a
            // spin counts as a miss for the policy even when it found the answer.
            bool descheduled = false;
            auto last = Clock::now();
            for (;;) {
                n = ::read(fromChild_, chunk, sizeof chunk);
                if (!(n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR))) {
                    break;
                }
                const auto now = Clock::now();
                descheduled = descheduled || now - last > std::chrono::microseconds(kSpinGap);
                last = now;
                if (now >= until) {
                    break;
                }
            }
            const bool hit =
                !(n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR));
            (hit ? spinHits_ : spinMisses_) += 1;
            spinPolicy_.record(hit && !descheduled);
        }
        if (n < 0) {
            // Sleep until the answer comes. Right after a message the answer is never there
            // yet without a spin, so there is no read before the poll.
            pollfd pfd{fromChild_, POLLIN, 0};
            const int ready = poll(&pfd, 1, msLeft(deadline));
            if (ready == 0) {
                return Status::Timeout;
            }
            if (ready < 0) {
                if (errno == EINTR) {
                    continue;
                }
                return Status::Error;
            }
            n = ::read(fromChild_, chunk, sizeof chunk);
        }
        if (n > 0) {
            buffer_.append(chunk, static_cast<std::size_t>(n));
            continue;
        }
        if (n == 0) {
            closeFd(fromChild_);
            return Status::Closed;
        }
        if (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK) {
            return Status::Error;
        }
    }
}

bool BotProcess::tryReap(double seconds) {
    if (reaped_ || pid_ < 0) {
        return reaped_;
    }
    const auto deadline = deadlineIn(seconds);
    for (;;) {
        siginfo_t info{};
        // Look without reaping: the group must stay addressable until it is killed.
        if (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
            info.si_pid == pid_) {
            return true;
        }
        if (Clock::now() >= deadline) {
            return false;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

std::string BotProcess::describeExit(double graceSeconds) {
    if (!tryReap(graceSeconds)) {
        return "closed its output";
    }
    if (!reaped_) {
        int st = 0;
        while (waitpid(pid_, &st, WNOHANG) == -1 && errno == EINTR) {
        }
        // Leave the group id valid for stop(): nothing else of ours can take this pid while the
        // rest of the group lives, and killing an empty group is harmless.
        status_ = st;
        reaped_ = true;
    }
    if (WIFEXITED(status_)) {
        const int code = WEXITSTATUS(status_);
        std::string why;
        if (code == 127) {
            why = " (command not found?)";
        } else if (code > 128 && code < 128 + 65) {
            // The shell's report of a command it ran that a signal ended.
            const char* name = sigabbrev_np(code - 128);
            why = " (its command was killed by signal " + std::to_string(code - 128) +
                  (name != nullptr ? std::string(", SIG") + name : std::string()) + ")";
        }
        return "exited with status " + std::to_string(code) + why;
    }
    if (WIFSIGNALED(status_)) {
        const int sig = WTERMSIG(status_);
        const char* name = sigabbrev_np(sig);
        return "was killed by signal " + std::to_string(sig) +
               (name != nullptr ? std::string(" (SIG") + name + ")" : std::string());
    }
    return "ended";
}

void BotProcess::releasePipeBlock() {
    if (!pipeBlocked_) {
        return;
    }
    pipeBlocked_ = false;
    // Stopped from another thread: that thread's block cannot be lifted from here, and its
    // SIGPIPE stays blocked (a write there to a closed pipe then fails with EPIPE).
    if (pipeBlockThread_ == std::this_thread::get_id()) {
        unblockSigpipeHere();
    }
}

void BotProcess::stop() {
    if (pid_ < 0) {
        return;
    }
    closeFd(toChild_); // end of input: a well-behaved bot exits now
    closeFd(fromChild_);
    releasePipeBlock();
    tryReap(0.05);
    kill(-pid_, SIGKILL); // the whole group, grandchildren included
    if (!reaped_) {
        int st = 0;
        while (waitpid(pid_, &st, 0) == -1 && errno == EINTR) {
        }
        status_ = st;
        reaped_ = true;
    }
    pid_ = -1;
}

} // namespace dodge::control
