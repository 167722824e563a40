/** --headless: the same engine without a screen, as fast as possible, with a JSON summary. */
#pragma once

#include "dodge/app/options.hpp"

#include <iosfwd>
#include <optional>
#include <string>

namespace dodge::app {

struct HeadlessOptions {
    std::string script;                ///< script file, "-" for stdin, "" for none
    std::optional<std::int64_t> ticks; ///< run length; default: until the first match ends
    std::string player = "";           ///< a demonstrator or cmd: bot driving the player
    std::string npc = "";              ///< --npc: a demonstrator or cmd: bot driving the NPC
    double botTimeout = 1.0;           ///< --bot-timeout seconds per exchange with a cmd: bot
    std::string botLog = "dodgeball-bot.log"; ///< --bot-log: where the bots' stderr goes
    std::string record;                       ///< --record FILE
    std::string trace;                        ///< --trace FILE: one JSON line per tick
    std::string save;     ///< --save PATH: load it (or start fresh), write it at the end
    bool fresh = false;   ///< --new
    double autosave = 60; ///< --autosave seconds (0 = only at the end), with --save
};

/**
 * Runs a headless game and prints the summary (JSON, one object, keys in docs/HEADLESS.md) on
 * `out`. Script directives fill in what the command line did not set explicitly. With --save it
 * autosaves every `autosave` seconds and saves at the end. SIGTERM, SIGHUP and SIGINT end the run
 * early: it saves, prints the summary with "stopped_by" and returns 0. Returns the exit code: 0;
 * 2 for a bad script, a bad value or an input over the memory budget; 1 when writing the save,
 * the recording or the summary fails (the message goes to `err`).
 */
int runHeadless(GameOptions options,
                const HeadlessOptions& headless,
                std::ostream& out,
                std::ostream& err);

} // namespace dodge::app
