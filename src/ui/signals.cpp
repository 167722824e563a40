// SignalGuard: flag-only handlers for INT/TERM/HUP/TSTP/CONT, blocked outside the input wait.
#include "dodge/ui/signals.hpp"

#include <cerrno>

namespace dodge::ui {

namespace {

volatile std::sig_atomic_t gTerminate = 0;
volatile std::sig_atomic_t gStop = 0;
volatile std::sig_atomic_t gContinue = 0;

constexpr int kSignals[5] = {SIGINT, SIGTERM, SIGHUP, SIGTSTP, SIGCONT};

extern "C" void onSignal(int sig) {
    switch (sig) {
    case SIGTSTP:
        gStop = 1;
        break;
    case SIGCONT:
        gContinue = 1;
        break;
    default:
        if (gTerminate == 0) {
            gTerminate = sig;
        }
        break;
    }
}

void blockedSet(sigset_t& set) {
    sigemptyset(&set);
    for (int s : kSignals) {
        sigaddset(&set, s);
    }
    sigaddset(&set, SIGWINCH);
}

void install(int sig, struct sigaction* old) {
    sigaction(sig, nullptr, old);
    // A signal ignored on entry (nohup, a shell without job control) stays ignored.
    if (old->sa_handler == SIG_IGN && sig != SIGCONT) {
        return;
    }
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; // no SA_RESTART: a signal must interrupt the wait
    sigaction(sig, &sa, nullptr);
}

} // namespace

SignalGuard::SignalGuard() {
    gTerminate = 0;
    gStop = 0;
    gContinue = 0;
    for (int i = 0; i < 5; ++i) {
        install(kSignals[i], &old_[i]);
    }
    sigset_t block;
    blockedSet(block);
    sigprocmask(SIG_BLOCK, &block, &oldMask_);
    waitMask_ = oldMask_;
    for (int s : kSignals) {
        sigdelset(&waitMask_, s);
    }
    sigdelset(&waitMask_, SIGWINCH);
}

SignalGuard::~SignalGuard() {
    // Unblock first, so anything pending lands in our flag handler, then restore the handlers.
    sigprocmask(SIG_SETMASK, &oldMask_, nullptr);
    for (int i = 0; i < 5; ++i) {
        sigaction(kSignals[i], &old_[i], nullptr);
    }
}

int SignalGuard::terminateSignal() const {
    return static_cast<int>(gTerminate);
}

bool SignalGuard::takeStop() {
    if (gStop == 0) {
        return false;
    }
    gStop = 0;
    return true;
}

bool SignalGuard::takeContinue() {
    if (gContinue == 0) {
        return false;
    }
    gContinue = 0;
    return true;
}

void SignalGuard::stopProcess() {
    const int saved = errno;
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    struct sigaction mine {};
    sigaction(SIGTSTP, &dfl, &mine);
    sigset_t tstp;
    sigemptyset(&tstp);
    sigaddset(&tstp, SIGTSTP);
    raise(SIGTSTP);                           // pending while blocked
    sigprocmask(SIG_UNBLOCK, &tstp, nullptr); // delivered now: the process stops here
    sigprocmask(SIG_BLOCK, &tstp, nullptr);   // ...and resumes here after SIGCONT
    sigaction(SIGTSTP, &mine, nullptr);
    gStop = 0;
    errno = saved;
}

} // namespace dodge::ui
