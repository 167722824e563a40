// The command line: play (default), --headless, and the subcommands.
#include "dodge/app/cli.hpp"

#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/budget.hpp"
#include "dodge/app/commands.hpp"
#include "dodge/app/headless.hpp"
#include "dodge/app/options.hpp"
#include "dodge/app/play.hpp"
#include "dodge/app/recorder.hpp"
#include "dodge/app/replay.hpp"
#include "dodge/app/save_session.hpp"
#include "dodge/app/session.hpp"
#include "dodge/app/trace.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/external_controller.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/persist/atomic_file.hpp"
#include "dodge/persist/save_store.hpp"
#include "dodge/ui/terminal.hpp"
#include "dodge/version.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <ios>
#include <iostream>
#include <new>
#include <system_error>

namespace dodge::app {

namespace {

constexpr const char* kDescription =
    "Dodgeball: a real-time grid dodgeball game in the terminal whose opponent learns to move by "
    "watching you play (online MDPs: frequency matrix, Laplace prior, value iteration).\n"
    "Keys in game: arrows/WASD/hjkl move, space throws, p pauses, ? help, q quits.";

struct SaveFlags {
    std::string path;
    bool fresh = false;
    double autosave = 60;
};

/** Watch mode's bots: --player and --npc as controllers (a cmd: bot answers within one tick
 *  unless --bot-timeout says otherwise). */
struct Bots {
    std::unique_ptr<control::Controller> player;
    std::unique_ptr<control::Controller> npc;
};

int play(GameOptions& o,
         const std::string& color,
         bool ascii,
         bool noIntro,
         double idlePause,
         const std::string& record,
         const SaveFlags& saveFlags,
         const HeadlessOptions& botFlags,
         bool timeoutGiven) {
    if (const core::Status e = finalize(o); !e) {
        std::cerr << "dodgeball: " << e.message() << "\n";
        return 2;
    }
    Bots bots;
    try {
        const double timeout = timeoutGiven ? botFlags.botTimeout : 1.0 / o.tps;
        if (!botFlags.player.empty()) {
            bots.player = control::makePlayer(
                botFlags.player, core::deriveSeed(o.game.seed, 0xbe), timeout, botFlags.botLog);
        }
        if (!botFlags.npc.empty()) {
            bots.npc = control::makePlayer(
                botFlags.npc, core::deriveSeed(o.game.seed, 0xbf), timeout, botFlags.botLog);
        }
    } catch (const control::BotError& e) {
        std::cerr << "dodgeball: " << e.what() << "\n";
        return 2;
    }
    // Refuse early, before the save is touched: a game needs a terminal.
    if (const std::string why = ui::Terminal::checkUsable(); !why.empty()) {
        std::cerr << "dodgeball: " << why << "\n";
        return 1;
    }
    const std::string savePath = saveFlags.path.empty() ? defaultSavePath() : saveFlags.path;
    if (saveFlags.fresh) {
        std::error_code ec;
        if ((std::filesystem::exists(savePath, ec) ||
             std::filesystem::exists(persist::backupPath(savePath), ec)) &&
            !confirmFresh(savePath, std::cin, std::cerr)) {
            std::cerr << "dodgeball: not starting fresh: " << savePath << " is unchanged\n";
            return 0;
        }
    }
    auto saves = SaveSession::open(savePath, o, saveFlags.fresh);
    if (!saves) {
        std::cerr << "dodgeball: " << saves.error->message() << "\n";
        return 2;
    }
    saves.session->setAutosaveInterval(saveFlags.autosave);
    Session session(playSessionOptions(o), std::move(saves.npc));
    session.setSaves(saves.session.get());
    session.setPlayer(std::move(bots.player));
    session.setNpcDriver(std::move(bots.npc));
    // What opening the save said is shown in the game (the screen would hide stderr), and
    // repeated on stderr after it.
    std::string notice;
    if (saves.loaded) {
        notice = fmt::format(
            "loaded {} ({} observations)", saves.session->path(), session.npc()->observations());
    }
    for (const auto& note : saves.notes) {
        notice += (notice.empty() ? "" : "; ") + note;
    }
    if (!notice.empty()) {
        session.flash(notice);
    }
    std::unique_ptr<Recorder> recorder;
    std::string replayError;
    if (!record.empty()) {
        auto opened = Recorder::open(record, o.game, o.tps);
        if (!opened) {
            std::cerr << "dodgeball: " << opened.message() << "\n";
            return 2;
        }
        recorder = std::move(opened).value();
        session.setRecorder(recorder.get());
        // The learner's start and what shapes it, for `dodgeball replay` (replay.hpp). If that
        // cannot be written the game still runs; the error is shown and reported at the end.
        if (const core::Status e = beginReplayRecording(
                *recorder, record, session, botFlags.npc.empty(), saves.session->path());
            !e) {
            replayError = e.message();
            session.flash(notice.empty() ? e.message() : notice + "; " + e.message());
        }
    }
    std::unique_ptr<Tracer> tracer;
    if (!botFlags.trace.empty()) {
        auto opened = Tracer::open(botFlags.trace);
        if (!opened) {
            std::cerr << "dodgeball: " << opened.message() << "\n";
            return 2;
        }
        tracer = std::move(opened).value();
        session.setTracer(tracer.get());
    }
    PlayOptions po;
    po.tps = o.tps;
    po.ascii = ascii;
    // A first start (no save loaded: a new learner) opens on the "how to play" card.
    po.intro = !noIntro && !saves.loaded;
    po.countdownSeconds = noIntro ? 0.0 : 3.0; // the first key and 3-2-1 (tests skip them)
    po.idlePauseSeconds = idlePause;
    po.color = color == "always"  ? ColorMode::Always
               : color == "never" ? ColorMode::Never
                                  : ColorMode::Auto;
    int code = runInteractive(session, po); // quit, SIGTERM, SIGHUP: all return here
    if (recorder) {
        // A full disk must not truncate a recording silently (the save is still written below).
        if (const core::Status finished = recorder->finish(); !finished) {
            std::cerr << "dodgeball: " << finished.message() << "\n";
            code = code == 0 ? 1 : code;
        }
    }
    if (!replayError.empty()) {
        std::cerr << "dodgeball: " << replayError << "\n";
        code = code == 0 ? 1 : code;
    }
    for (const auto& note : saves.notes) {
        std::cerr << "dodgeball: " << note << "\n";
    }
    if (!session.botError().empty()) {
        std::cerr << "dodgeball: " << session.botError() << "\n";
    }
    if (const core::Status error = saves.session->saveNow(*session.npc(), session.world().tick);
        !error) {
        std::cerr << "dodgeball: " << error.message() << "\n";
        return code == 0 ? 1 : code;
    }
    return code;
}

} // namespace

bool confirmFresh(const std::string& savePath, std::istream& in, std::ostream& out) {
    out << "dodgeball: --new forgets what the NPC learned in " << savePath
        << " (it is kept as a backup, " << persist::resetBackupPath(savePath, "<date>", false)
        << "). Start fresh? [y/N] " << std::flush;
    std::string line;
    if (!std::getline(in, line)) {
        out << "\n";
        return false;
    }
    return !line.empty() && (line[0] == 'y' || line[0] == 'Y');
}

namespace {

int runCliUnguarded(int argc, char** argv) {
    CLI::App app{kDescription, "dodgeball"};
    // Parser errors start like every other error (subcommands inherit this when added).
    app.failure_message([](const CLI::App* a, const CLI::Error& e) {
        return "dodgeball: " + CLI::FailureMessage::simple(a, e);
    });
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
    app.add_option(
        "--script", h.script, "Script of per-tick commands (- for stdin); see docs/SCRIPTS.md");
    ticksOpt =
        app.add_option("--ticks", ticks, "Headless: run this many ticks (default: one match)")
            ->check(CLI::Range(std::int64_t{0}, core::kMaxRunTicks)); // @ticks's range too
    const std::string demos = control::demonstratorNamesText();
    const CLI::Validator playerSpec(
        [demos](std::string& text) -> std::string {
            if (control::isBotSpec(text) || control::isDemonstratorName(text)) {
                return {};
            }
            return fmt::format("'{}' is neither a demonstrator ({}) nor cmd:COMMAND", text, demos);
        },
        "PLAYER");
    app.add_option(
           "--player",
           h.player,
           "A bot plays the player (in play: watch mode): " + demos +
               ", or cmd:COMMAND / cmd:NAME=COMMAND, an external program (docs/PROTOCOL.md)")
        ->check(playerSpec);
    app.add_option("--npc",
                   h.npc,
                   "A demonstrator or cmd:COMMAND drives the NPC instead of the learner (which "
                   "still watches)")
        ->check(playerSpec);
    CLI::Option* botTimeoutOpt =
        app.add_option("--bot-timeout",
                       h.botTimeout,
                       "Seconds a cmd: bot may take to answer one tick (play: one tick at --tps)")
            ->check(kFinite)
            ->check(CLI::Range(0.001, 3600.0))
            ->capture_default_str();
    app.add_option("--bot-log", h.botLog, "File the cmd: bots' stderr is appended to")
        ->capture_default_str();
    app.add_option("--record", h.record, "Write this session's commands as a replayable script");
    app.add_option("--trace",
                   h.trace,
                   "Write one JSON line per tick: positions, score, the learner's counts, a hash "
                   "of the current policy");
    app.add_option("--color", color, "Colours: auto (honours NO_COLOR), always, never")
        ->check(CLI::IsMember({"auto", "always", "never"}))
        ->capture_default_str();
    app.add_flag("--ascii", ascii, "ASCII glyphs even under a UTF-8 locale");
    bool noIntro = false;
    app.add_flag("--no-intro",
                 noIntro,
                 "Skip the 'how to play' card a first start (no save yet) opens on, the wait "
                 "for a first key and the 3-2-1 before each match");
    double idlePause = 60;
    app.add_option("--idle-pause",
                   idlePause,
                   "Pause the game after this many seconds without a key (0 = never; watch mode "
                   "never pauses itself)")
        ->check(kFinite)
        ->check(CLI::Range(0.0, 1e9))
        ->capture_default_str();
    SaveFlags saveFlags;
    app.add_option("--save",
                   saveFlags.path,
                   "Save file (play default: saves/default.dbsave; headless: none unless given)");
    app.add_flag("--new",
                 saveFlags.fresh,
                 "Start the NPC fresh (the game asks first); the old save is kept as "
                 "NAME.before-reset-DATE.dbsave (the last 3 kept)");
    app.add_option("--autosave", saveFlags.autosave, "Seconds between autosaves (0 = on quit only)")
        ->check(kFinite)
        ->check(CLI::Range(0.0, 1e9))
        ->capture_default_str();
    addMemoryFlag(app);

    CommandContext ctx;
    addMdpCommands(app, ctx);
    addSaveCommands(app, ctx);
    addExperimentCommand(app, ctx);
    addReplayCommand(app, ctx);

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
            h.save = saveFlags.path;
            h.fresh = saveFlags.fresh;
            h.autosave = saveFlags.autosave;
            return runHeadless(options, h, std::cout, std::cerr);
        }
        if (!h.script.empty() || ticksOpt->count() > 0) {
            std::cerr << "dodgeball: --script and --ticks need --headless\n";
            return 2;
        }
        return play(options,
                    color,
                    ascii,
                    noIntro,
                    idlePause,
                    h.record,
                    saveFlags,
                    h,
                    botTimeoutOpt->count() > 0);
    }
    return ctx.exitCode;
}

} // namespace

int runCli(int argc, char** argv) {
    // The one top-level guard: whatever escapes a command ends with "dodgeball: ..." and a
    // documented exit code (docs/SAVES.md, "Exit codes of every command"), never with an uncaught
    // exception's SIGABRT.
    int code = 0;
    try {
        code = runCliUnguarded(argc, argv);
    } catch (const std::bad_alloc&) {
        std::cerr << "dodgeball: out of memory: the input needs more memory than this machine "
                     "gives; use a smaller configuration or file\n";
        return 2;
    } catch (const std::ios_base::failure& e) {
        std::cerr << "dodgeball: I/O error: " << e.what() << "\n";
        return 1;
    } catch (const std::system_error& e) {
        std::cerr << "dodgeball: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "dodgeball: " << e.what() << "\n";
        return 1;
    }
    // Output that never reached its file (a full disk, /dev/full, a closed pipe) is a failure.
    errno = 0;
    std::cout.flush();
    if (!std::cout) {
        std::cerr << "dodgeball: cannot write the output"
                  << (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string())
                  << "\n";
        return code == 0 ? 1 : code;
    }
    return code;
}

} // namespace dodge::app
