/** Signal handling for the interactive loop: handlers only set flags; the loop acts on them. */
#pragma once

#include <csignal>

namespace dodge::ui {

/**
 * While alive: SIGINT, SIGTERM and SIGHUP set a "terminate" flag, SIGTSTP a "stop" flag and
 * SIGCONT a "continued" flag, and nothing else happens in the handler. These signals and SIGWINCH
 * are blocked except while the loop waits for input (Terminal::wait unblocks them atomically with
 * ppoll), so a signal always wakes the wait instead of slipping in just before it.
 *
 * Create it before the Terminal, so curses sees our handlers and does not install its own for
 * SIGINT/SIGTERM/SIGTSTP (it still installs its SIGWINCH handler, which produces KEY_RESIZE).
 * A signal other than SIGCONT that was ignored on entry (nohup) stays ignored. Only one guard may
 * exist at a time. The destructor restores the previous handlers and signal mask.
 */
class SignalGuard {
public:
    SignalGuard();
    ~SignalGuard();
    SignalGuard(const SignalGuard&) = delete;
    SignalGuard& operator=(const SignalGuard&) = delete;

    /** The signal that asked us to end (SIGINT, SIGTERM, SIGHUP), 0 when none. */
    int terminateSignal() const;
    /** True once per ^Z (SIGTSTP) received. */
    bool takeStop();
    /** True once per SIGCONT received. */
    bool takeContinue();

    /** The mask to wait under: the one from before the guard, with our signals unblocked. */
    const sigset_t& waitMask() const { return waitMask_; }

    /**
     * Stop the process as ^Z would (default SIGTSTP action) and return after SIGCONT. Call with
     * the terminal already restored (Terminal::suspend).
     */
    void stopProcess();

private:
    sigset_t oldMask_{};
    sigset_t waitMask_{};
    struct sigaction old_[5]{};
};

} // namespace dodge::ui
