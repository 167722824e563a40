/** The interactive game: the fixed-tick loop that drives a Session on the terminal. */
#pragma once

#include "dodge/ui/screen.hpp"
#include "dodge/ui/terminal.hpp"

#include <chrono>
#include <csignal>
#include <functional>
#include <optional>
#include <string>

namespace dodge::ui {
class SignalGuard;
}

namespace dodge::app {

class Session;

using ColorMode = ui::ColorMode;

struct PlayOptions {
    double tps = 10.0;  ///< ticks per second (values <= 0 or not finite mean 10)
    bool ascii = false; ///< ASCII glyphs even under a UTF-8 locale
    ColorMode color = ColorMode::Auto;
    double nextMatchDelay = 5.0; ///< seconds after a match ends before the next starts by itself
    double flashSeconds = 2.0;   ///< how long a session message stays on the status line
    bool intro = false;          ///< start on the "how to play" card (first start; --no-intro)
    /** The keyboard plays: pause after this many seconds without a key (an abandoned game, a
     *  hung SSH client, does not play on forever); 0 = never (a driver without a keyboard). */
    double idlePauseSeconds = 60.0;
    /** The keyboard plays: the first match waits for a key, and the world then (and after every
     *  match restart, pause, help or prompt) waits this many seconds, counted down 3-2-1 on
     *  screen, before it ticks. 0 = off (--no-intro; watch mode has it off always). */
    double countdownSeconds = 3.0;
};

/**
 * The fair start (issue 12): the world does not tick under a player who has not pressed a key
 * yet, nor the moment they return to it. The loop tells it each wake whether something else holds
 * the world (pause, help, a prompt, the intro card, match over); when that hold ends, or the
 * first key comes, it counts down before the world may tick again. Time is passed in, so tests
 * drive it with a fake clock.
 */
class StartGate {
public:
    using Clock = std::chrono::steady_clock;

    StartGate() = default;
    /** `awaitKey`: the first match waits for a key (off when an intro card already does). */
    StartGate(Clock::duration countdown, bool awaitKey);

    bool enabled() const { return countdown_ > Clock::duration::zero(); }
    /** Waiting for the player's first key ("press any key to start"). */
    bool awaitingKey() const { return awaitingKey_; }
    /** The first key: the countdown starts at the next update(). */
    void keyPressed();
    /** Once per wake, before deciding to tick: `held` = something else holds the world now. */
    void update(bool held, Clock::time_point now);
    /** The gate holds the world: awaiting the first key, or counting down. */
    bool holding() const { return awaitingKey_ || end_.has_value(); }
    /** The countdown's number on screen (3, 2, 1), 0 when not counting down. */
    int secondsLeft(Clock::time_point now) const;
    /** When the screen next changes (the next number, or the end), if counting down. */
    std::optional<Clock::time_point> nextChange(Clock::time_point now) const;

private:
    Clock::duration countdown_{};
    bool awaitingKey_ = false;
    bool wasHeld_ = true; ///< the world starts held: the first release counts down
    std::optional<Clock::time_point> end_;
};

/** How the interactive game ended. */
struct PlayResult {
    enum class Reason { Quit, Signal, InputClosed, NoTerminal, Error };
    int exitCode = 0; ///< 0 after q, a signal or a closed input; 1 when it could not run
    Reason reason = Reason::Quit;
    int signal = 0;      ///< for Reason::Signal: SIGINT, SIGTERM or SIGHUP
    std::string message; ///< one line for stderr (no "dodgeball:" prefix), "" when none
};

/**
 * Play on the terminal until q, SIGINT/SIGTERM/SIGHUP, or the input closing. Ticks run from a
 * steady_clock deadline (keys never speed the game up; missed ticks are dropped, not caught up),
 * and the loop sleeps in ppoll until the next deadline or key (indefinitely while paused). The
 * terminal is restored before this returns, on every path; it prints nothing. The caller saves
 * what it wants (e.g. after Reason::Signal for SIGHUP) and prints `message`.
 */
PlayResult playInteractive(Session& session, const PlayOptions& options);

/**
 * The process signals the loop acts on: ui::SignalGuard's in the game (playInteractive); a test
 * fakes them.
 */
class PlaySignals {
public:
    virtual ~PlaySignals() = default;
    /** The signal that asked us to end (SIGINT, SIGTERM, SIGHUP), 0 when none. */
    virtual int terminateSignal() const = 0;
    /** True once per ^Z (SIGTSTP) received. */
    virtual bool takeStop() = 0;
    /** True once per SIGCONT received. */
    virtual bool takeContinue() = 0;
    /** Stop the process as ^Z would and return once continued (the screen is suspended). */
    virtual void stopProcess() = 0;
    /** The mask Screen::wait waits under; nullptr keeps the current one. */
    virtual const sigset_t* waitMask() const = 0;
};

/** The game's signals: a ui::SignalGuard's flags and wait mask (play and replay). */
class GuardSignals final : public PlaySignals {
public:
    explicit GuardSignals(ui::SignalGuard& guard) : guard_(guard) {}
    int terminateSignal() const override;
    bool takeStop() override;
    bool takeContinue() override;
    void stopProcess() override;
    const sigset_t* waitMask() const override;

private:
    ui::SignalGuard& guard_;
};

/** The loop's clock: steady_clock::now in the game; a test passes a fake clock that its
 *  Screen::wait advances, so a minute of play runs in milliseconds without sleeping. */
using PlayClock = std::function<StartGate::Clock::time_point()>;

/**
 * The loop of playInteractive() on any screen: the same keys, ticks, holds and frames, with the
 * time from `clock` (empty = steady_clock::now). The screen is restored before this returns, on
 * every path (an exception too: Reason::Error).
 */
PlayResult playOn(Session& session,
                  const PlayOptions& options,
                  ui::Screen& screen,
                  PlaySignals& signals,
                  PlayClock clock = {});

/** playInteractive(), then print the message (if any) as "dodgeball: ..." on stderr. */
int runInteractive(Session& session, const PlayOptions& options);

} // namespace dodge::app
