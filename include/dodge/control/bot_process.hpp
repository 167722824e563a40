/** A child process spoken to in lines over pipes: the transport of the external player protocol. */
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <sys/types.h>
#include <thread>

namespace dodge::control {

/**
 * Runs `/bin/sh -c COMMAND` in its own process group, with its stdin and stdout as pipes to us
 * and its stderr appended to a log file (never the terminal). Lines go both ways; reads and
 * writes wait at most a timeout. The destructor (and stop()) closes the pipes, gives the process
 * a moment to exit on end of input, then kills its whole process group and reaps it: no zombie,
 * no orphaned grandchild. Not thread-safe; one object per thread.
 */
class BotProcess {
public:
    /** Starts `command`; nullptr and `error` set when it cannot (no pipe, no log, no fork). */
    static std::unique_ptr<BotProcess>
    start(const std::string& command, const std::string& logPath, std::string& error);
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
    /** Reads one line (without its newline) into `line`. Closed: end of file before a newline. */
    Status readLine(std::string& line, double timeoutSeconds);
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
    bool pipeBlocked_ = false;
    std::thread::id pipeBlockThread_;
    bool tryReap(double seconds);
    void releasePipeBlock();
};

} // namespace dodge::control
