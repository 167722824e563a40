/** A child process spoken to in lines over pipes: the transport of the external player protocol. */
#pragma once

#include "dodge/core/result.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <string_view>
#include <sys/types.h>
#include <thread>

namespace dodge::control {

/**
 * When a read should spin before it sleeps: while the spins find what they wait for. Spins go
 * in probes of kProbe reads; a probe with two misses ends at once and starts a pause of reads
 * that do not spin, 16 reads long and doubling (up to kMaxPause) while probes keep failing; a
 * probe with at most one miss resets the pause. So a peer that answers within the spin (on
 * another CPU) is met spinning, and a slow peer, or one that shares our CPU (where a spin only
 * keeps it from running), costs one failed probe every kMaxPause reads at most.
 */
class SpinPolicy {
public:
    static constexpr int kProbe = 8;
    static constexpr int kMaxPause = 4096;
    /** Whether this read spins (call once per read; record() its outcome if it did). */
    bool shouldSpin() {
        if (pause_ > 0) {
            --pause_;
            return false;
        }
        return true;
    }
    void record(bool hit) {
        ++reads_;
        misses_ += hit ? 0 : 1;
        if (misses_ >= 2) {
            pauseLength_ = std::clamp(pauseLength_ * 2, 16, kMaxPause);
            pause_ = pauseLength_;
            reads_ = misses_ = 0;
        } else if (reads_ >= kProbe) {
            pauseLength_ = 0;
            reads_ = misses_ = 0;
        }
    }

private:
    int reads_ = 0;
    int misses_ = 0;
    int pause_ = 0;
    int pauseLength_ = 0;
};

/**
 * Runs `/bin/sh -c COMMAND` in its own process group, with its stdin and stdout as pipes to us
 * and its stderr appended to a log file (never the terminal). Lines go both ways; reads and
 * writes wait at most a timeout. The destructor (and stop()) closes the pipes, gives the process
 * a moment to exit on end of input, then kills its whole process group and reaps it: no zombie,
 * no orphaned grandchild. Not thread-safe; one object per thread.
 */
class BotProcess {
public:
    /** Starts `command`, or why it cannot (no pipe, no log, no fork). */
    static core::Result<std::unique_ptr<BotProcess>> start(const std::string& command,
                                                           const std::string& logPath);
    ~BotProcess();
    BotProcess(const BotProcess&) = delete;
    BotProcess& operator=(const BotProcess&) = delete;

    enum class Status { Ok, Timeout, Closed, TooLong, Error };
    /**
     * Writes `line` and a newline, in one write when the pipe has room. A dead reader gives
     * Closed, not SIGPIPE: SIGPIPE is blocked in the calling thread from the first write until
     * this object stops (by a thread-local count shared by the bots of a thread; a SIGPIPE
     * raised meanwhile by other writes is delivered when the count drops to 0).
     */
    Status writeLine(std::string_view line, double timeoutSeconds);
    /**
     * Reads one line (without its newline) into `line`. Closed: end of file before a newline.
     * With a spin (setSpin), it first tries non-blocking reads for up to that long (never past
     * the timeout) before it sleeps in poll(): an answer that comes within microseconds is then
     * taken without the sleep and wake-up, which on a VM cost more than the round trip itself.
     * A spin that keeps missing (the bot is slow, or shares our CPU: a spin during which we were
     * descheduled counts as a miss) is skipped for a while (SpinPolicy), so a slow bot costs
     * next to no CPU.
     */
    Status readLine(std::string& line, double timeoutSeconds);
    /** Sets the spin before each read's poll(), in microseconds (0, the default: none). */
    void setSpin(int micros) { spinMicros_ = std::max(0, micros); }
    int spin() const { return spinMicros_; }
    /** `micros` when this process may run on more than one CPU, else 0 (on one CPU a spin only
     *  delays the bot it waits for). */
    static int spinOnThisMachine(int micros);
    /** The spin the benchmark and `examples/bot.cpp --spin` use when asked to spin. */
    static constexpr int kSpinMicros = 50;
    /** Microseconds between two reads of a spin that say we were descheduled meanwhile. */
    static constexpr int kSpinGap = 15;
    /** Reads that spun and found the answer, and reads that spun in vain (for the benchmark). */
    long spinHits() const { return spinHits_; }
    long spinMisses() const { return spinMisses_; }
    /** After Closed: how the process ended ("exited with status 3", "was killed by signal 11"),
     *  waiting up to `graceSeconds` for it; "closed its output" when it is still running. */
    std::string describeExit(double graceSeconds);
    /** Ends the process group now (idempotent). */
    void stop();

    pid_t pid() const { return pid_; }
    const std::string& logPath() const { return logPath_; }
    /** Longest line accepted from the bot. */
    static constexpr std::size_t kMaxLine = 1 << 16;

private:
    BotProcess() = default;
    pid_t pid_ = -1;
    bool reaped_ = false;
    int status_ = 0; ///< waitpid status once reaped
    int toChild_ = -1;
    int fromChild_ = -1;
    std::string logPath_;
    std::string buffer_; ///< bytes read past the last returned line
    std::size_t scanned_ = 0;
    std::string out_; ///< the line being written, reused
    int spinMicros_ = 0;
    SpinPolicy spinPolicy_;
    long spinHits_ = 0;
    long spinMisses_ = 0;
    bool pipeBlocked_ = false;
    std::thread::id pipeBlockThread_;
    bool tryReap(double seconds);
    void releasePipeBlock();
};

} // namespace dodge::control
