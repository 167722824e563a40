// `dodgeball replay FILE`: a recorded interactive game again, in the terminal or headless.
#include "dodge/app/commands.hpp"
#include "dodge/app/replay.hpp"

#include <iostream>
#include <memory>

namespace dodge::app {

void addReplayCommand(CLI::App& root, CommandContext& ctx) {
    auto o = std::make_shared<ReplayOptions>();
    CLI::App* cmd = root.add_subcommand(
        "replay",
        "Replay a game recorded with --record, learner included (docs/REPLAY.md): pause, step, "
        "speed, seek, the debug pane");
    cmd->add_option("FILE", o->file, "The recording")->required();
    cmd->add_option(
        "--save", o->save, "The start save, instead of FILE.start.dbsave (its hash must match)");
    cmd->add_flag("--headless", o->headless, "Re-run it without a screen; print a JSON summary");
    cmd->add_option("--trace", o->trace, "With --headless: one JSON line per tick (as --trace)");
    cmd->add_option("--seek", o->seek, "Start at this tick (re-simulated from the start)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_flag("--ascii", o->ascii, "ASCII glyphs even under a UTF-8 locale");
    cmd->add_option("--color", o->color, "Colours: auto (honours NO_COLOR), always, never")
        ->check(CLI::IsMember({"auto", "always", "never"}))
        ->capture_default_str();
    cmd->callback([o, &ctx] {
        if (!o->headless && !o->trace.empty()) {
            std::cerr << "dodgeball: replay: --trace needs --headless\n";
            ctx.exitCode = 2;
            return;
        }
        ctx.exitCode =
            o->headless ? runReplayHeadless(*o, std::cout, std::cerr) : runReplayInteractive(*o);
    });
}

} // namespace dodge::app
