/** The interactive game: the fixed-tick loop that drives a Session on the terminal. */
#pragma once

#include "dodge/ui/terminal.hpp"

#include <string>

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

/** playInteractive(), then print the message (if any) as "dodgeball: ..." on stderr. */
int runInteractive(Session& session, const PlayOptions& options);

} // namespace dodge::app
