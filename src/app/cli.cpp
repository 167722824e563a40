// The command line: play (default), --headless, and the subcommands.
#include "dodge/app/cli.hpp"

#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/commands.hpp"
#include "dodge/app/headless.hpp"
#include "dodge/app/options.hpp"
#include "dodge/app/play.hpp"
#include "dodge/app/recorder.hpp"
#include "dodge/app/session.hpp"
#include "dodge/version.hpp"

#include <fmt/format.h>
#include <iostream>

namespace dodge::app {

namespace {

constexpr const char* kDescription =
    "Dodgeball: a real-time grid dodgeball game in the terminal whose opponent learns to move by "
    "watching you play (online MDPs: frequency matrix, Laplace prior, value iteration).\n"
    "Keys in game: arrows/WASD/hjkl move, space throws, p pauses, ? help, q quits.";

int play(GameOptions& o, const std::string& color, bool ascii, const std::string& record) {
    if (const auto e = finalize(o)) {
        std::cerr << "dodgeball: " << *e << "\n";
        return 2;
    }
    Session::Options so;
    so.game = o.game;
    so.agent = o.agent;
    so.mode = o.mode;
    so.trainTicks = o.trainTicks;
    so.tps = o.tps;
    so.background = true;
    so.klThreshold = o.klThreshold;
    so.minSolveInterval = o.minSolveInterval;
    Session session(so);
    std::unique_ptr<Recorder> recorder;
    if (!record.empty()) {
        std::string error;
        recorder = Recorder::open(record, o.game, o.tps, error);
        if (!recorder) {
            std::cerr << "dodgeball: " << error << "\n";
            return 2;
        }
        session.setRecorder(recorder.get());
    }
    PlayOptions po;
    po.tps = o.tps;
    po.ascii = ascii;
    po.color = color == "always"  ? ColorMode::Always
               : color == "never" ? ColorMode::Never
                                  : ColorMode::Auto;
    const int code = runInteractive(session, po);
    if (recorder) {
        recorder->finish();
    }
    return code;
}

} // namespace

int runCli(int argc, char** argv) {
    CLI::App app{kDescription, "dodgeball"};
    app.set_version_flag("--version", std::string("dodgeball ") + kVersion);
    app.require_subcommand(0, 1);
    app.fallthrough(false);

    GameOptions options;
    addGameFlags(app, options);
    addAgentFlags(app, options);
    bool headless = false;
    HeadlessOptions h;
    CLI::Option* ticksOpt = nullptr;
    std::int64_t ticks = 0;
    std::string color = "auto";
    bool ascii = false;
    app.add_flag("--headless", headless, "Run without a screen, as fast as possible; print JSON");
    app.add_option("--script", h.script, "Script of per-tick commands (- for stdin); see README");
    ticksOpt =
        app.add_option("--ticks", ticks, "Headless: run this many ticks (default: one match)")
            ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
    app.add_option("--player",
                   h.player,
                   "Headless: a bot plays the player: sidestepper, kiter, charger, random")
        ->check(CLI::IsMember({"sidestepper", "kiter", "charger", "random"}));
    app.add_option("--record", h.record, "Write this session's commands as a replayable script");
    app.add_option("--color", color, "Colours: auto (honours NO_COLOR), always, never")
        ->check(CLI::IsMember({"auto", "always", "never"}))
        ->capture_default_str();
    app.add_flag("--ascii", ascii, "ASCII glyphs even under a UTF-8 locale");

    CommandContext ctx;
    addMdpCommands(app, ctx);
    addSaveCommands(app, ctx);
    addExperimentCommand(app, ctx);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    if (app.get_subcommands().empty()) {
        if (headless) {
            if (ticksOpt->count() > 0) {
                h.ticks = ticks;
            }
            return runHeadless(options, h, std::cout, std::cerr);
        }
        if (!h.script.empty() || ticksOpt->count() > 0 || !h.player.empty()) {
            std::cerr << "dodgeball: --script, --ticks and --player need --headless\n";
            return 2;
        }
        return play(options, color, ascii, h.record);
    }
    return ctx.exitCode;
}

} // namespace dodge::app
