// --headless: scripted or bot-driven runs with a deterministic JSON summary.
#include "dodge/app/headless.hpp"

#include "dodge/agent/agent_settings.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/agent/tick_driver.hpp"
#include "dodge/app/budget.hpp"
#include "dodge/app/recorder.hpp"
#include "dodge/app/save_session.hpp"
#include "dodge/app/trace.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/external_controller.hpp"
#include "dodge/control/script_controller.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/budget.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/persist/atomic_file.hpp"
#include "dodge/version.hpp"

#include <array>
#include <csignal>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>

namespace dodge::app {

namespace {

/** A script file's text (a regular file, or "-" for stdin) read in bounded chunks: at most what
 *  the memory budget allows for its text and parsed runs. `ioFailure`: the read failed mid-file
 *  (an I/O error, exit 1, not a refused input). */
core::Result<std::string> readScript(const std::string& path, bool& ioFailure) {
    const std::uint64_t limit = inputByteLimit(core::kBytesPerScriptByte);
    persist::ReadResult r = persist::readInput(path, limit);
    const std::string shown = path == "-" ? "standard input" : "'" + path + "'";
    switch (r.status) {
    case persist::ReadResult::Status::Ok:
        return std::move(r.bytes);
    case persist::ReadResult::Status::TooLarge:
        return core::Status::fail("--script " + shown + ": larger than " + formatBytes(limit) +
                                  ", the most a script may be under the memory budget of " +
                                  formatBytes(core::budget().memoryBytes) +
                                  " (raise it with --max-memory)");
    case persist::ReadResult::Status::Missing:
    case persist::ReadResult::Status::Error:
        break;
    }
    ioFailure = r.ioFailure;
    return core::Status::fail("--script " + shown + ": cannot read: " + r.error);
}

/**
 * While alive, SIGTERM, SIGHUP and SIGINT only set a flag, which the headless loop polls once per
 * tick: the run then stops, saves (with --save) and prints its summary, and exits 0, as the game
 * does. A signal ignored on entry (nohup) stays ignored.
 */
volatile std::sig_atomic_t gHeadlessStop = 0;
extern "C" void onHeadlessSignal(int sig) {
    if (gHeadlessStop == 0) {
        gHeadlessStop = sig;
    }
}

class StopSignals {
public:
    StopSignals() {
        gHeadlessStop = 0;
        for (std::size_t i = 0; i < kSignals.size(); ++i) {
            sigaction(kSignals[i], nullptr, &old_[i]);
            if (old_[i].sa_handler == SIG_IGN) {
                continue;
            }
            struct sigaction sa {};
            sa.sa_handler = onHeadlessSignal;
            sigemptyset(&sa.sa_mask);
            sa.sa_flags = SA_RESTART;
            sigaction(kSignals[i], &sa, nullptr);
        }
    }
    ~StopSignals() {
        for (std::size_t i = 0; i < kSignals.size(); ++i) {
            sigaction(kSignals[i], &old_[i], nullptr);
        }
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;
    int received() const { return static_cast<int>(gHeadlessStop); }

private:
    static constexpr std::array<int, 3> kSignals{SIGTERM, SIGHUP, SIGINT};
    std::array<struct sigaction, 3> old_{};
};

const char* signalName(int sig) {
    return sig == SIGTERM  ? "SIGTERM"
           : sig == SIGHUP ? "SIGHUP"
           : sig == SIGINT ? "SIGINT"
                           : "signal";
}

/** Script directives fill in only what the command line did not set. */
void applyScriptDefaults(const control::ScriptDirectives& d, GameOptions& o) {
    auto given = [](CLI::Option* opt) { return opt != nullptr && opt->count() > 0; };
    for (std::size_t i = 0; i < core::kGameSettingCount; ++i) {
        const core::GameSetting& s = core::kGameSettings[i];
        if (!d.has(s) || given(o.gameFlags[i])) {
            continue;
        }
        if (s.type == core::SettingType::Size) {
            o.arena = core::settingText(s, d.game); // finalize() reads the size from the text
        } else {
            core::copySetting(s, d.game, o.game);
        }
    }
    if (d.tps && !given(o.tpsOpt)) {
        o.tps = *d.tps;
    }
}

nlohmann::ordered_json configJson(const GameOptions& o) {
    const auto& g = o.game;
    const auto& a = o.agent;
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const std::size_t i : core::kGameSaveOrder) {
        const core::GameSetting& s = core::kGameSettings[i];
        if ((s.use & core::kUseJson) == 0) {
            continue;
        }
        const std::string key(s.json);
        switch (s.type) {
        case core::SettingType::Size:
            j[key] = {g.*s.member, g.*s.member2};
            break;
        case core::SettingType::Int:
            j[key] = g.*s.member;
            break;
        case core::SettingType::Seed:
            j[key] = g.*s.seed;
            break;
        }
    }
    for (const agent::AgentSetting& s : agent::kAgentSettings) {
        if ((s.use & agent::kAgentJson) == 0) {
            continue;
        }
        const std::string key(s.json);
        const std::optional<double> v = agent::agentSettingValue(s, a);
        switch (s.type) {
        case agent::AgentSettingType::Int:
            j[key] = static_cast<int>(*v);
            break;
        case agent::AgentSettingType::Bool:
            j[key] = *v != 0.0;
            break;
        case agent::AgentSettingType::Choice:
            j[key] = s.codeName(s.code(a));
            break;
        case agent::AgentSettingType::Real:
        case agent::AgentSettingType::Auto:
            j[key] = v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json("auto");
            break;
        }
    }
    for (const RunSetting& s : kRunSettings) {
        if ((s.use & kRunJson) == 0) {
            continue;
        }
        const std::string key(s.json);
        switch (s.type) {
        case RunSettingType::Choice:
            j[key] = std::string(s.valueName(o));
            break;
        case RunSettingType::Ticks:
            j[key] = o.*s.ticks;
            break;
        case RunSettingType::Real:
        case RunSettingType::Tps:
            j[key] = o.*s.real;
            break;
        case RunSettingType::Bool:
            j[key] = o.*s.flag;
            break;
        }
    }
    return j;
}

} // namespace

int runHeadless(GameOptions o, const HeadlessOptions& h, std::ostream& out, std::ostream& err) {
    std::shared_ptr<const control::Script> script;
    if (!h.script.empty()) {
        bool ioFailure = false;
        const core::Result<std::string> text = readScript(h.script, ioFailure);
        if (!text) {
            err << "dodgeball: " << text.message() << "\n";
            return ioFailure ? 1 : 2; // a read that failed mid-file is an I/O error
        }
        auto parsed = control::parseScript(*text, h.script == "-" ? "<stdin>" : h.script);
        if (!parsed) {
            err << "dodgeball: " << parsed.error().message << "\n";
            return 2;
        }
        script = std::make_shared<const control::Script>(std::move(parsed).script());
        applyScriptDefaults(script->directives(), o);
    }
    if (const core::Status e = finalize(o); !e) {
        err << "dodgeball: " << e.message() << "\n";
        return 2;
    }
    std::optional<std::int64_t> ticks = h.ticks;
    if (!ticks && script && script->directives().ticks) {
        ticks = *script->directives().ticks;
    }
    if (!ticks && script && script->hasNpc()) {
        ticks = script->tickCount(); // a recording replays exactly as long as it was recorded
    }

    core::World world = core::makeWorld(o.game);
    std::unique_ptr<control::Controller> player;
    std::unique_ptr<control::Controller> botNpc; // --npc: a bot or demonstrator drives the NPC
    try {
        if (!h.player.empty()) {
            player = control::makePlayer(
                h.player, core::deriveSeed(o.game.seed, 0xbe), h.botTimeout, h.botLog);
            if (!player) {
                err << "dodgeball: --player: unknown demonstrator '" << h.player << "'\n";
                return 2;
            }
        }
        if (!h.npc.empty()) {
            botNpc = control::makePlayer(
                h.npc, core::deriveSeed(o.game.seed, 0xbf), h.botTimeout, h.botLog);
            if (!botNpc) {
                err << "dodgeball: --npc: unknown demonstrator '" << h.npc << "'\n";
                return 2;
            }
        }
    } catch (const control::BotError& e) {
        err << "dodgeball: " << e.what() << "\n";
        return 2;
    }
    if (player) {
    } else if (script) {
        player = std::make_unique<control::ScriptController>(script);
    } else {
        player = std::make_unique<control::IdleController>();
    }
    // Headless runs write a save only with --save, so their output stays deterministic.
    std::unique_ptr<SaveSession> saves;
    std::unique_ptr<agent::LearningNpc> owned;
    if (!h.save.empty()) {
        auto opened = SaveSession::open(h.save, o, h.fresh);
        if (!opened) {
            err << "dodgeball: " << opened.error->message() << "\n";
            return 2;
        }
        for (const auto& note : opened.notes) {
            err << "dodgeball: " << note << "\n";
        }
        saves = std::move(opened.session);
        owned = std::move(opened.npc);
        saves->setAutosaveInterval(h.autosave);
    } else {
        owned = std::make_unique<agent::LearningNpc>(o.agent, world.arena, o.game.seed);
    }
    agent::LearningNpc& learner = *owned;
    learner.setMode(o.mode);
    std::unique_ptr<control::ScriptController> scriptedNpc;
    if (script && script->hasNpc()) {
        scriptedNpc = std::make_unique<control::ScriptController>(script);
    }
    control::Controller& npc = botNpc        ? *botNpc
                               : scriptedNpc ? static_cast<control::Controller&>(*scriptedNpc)
                                             : static_cast<control::Controller&>(learner);

    std::unique_ptr<Recorder> recorder;
    if (!h.record.empty()) {
        auto opened = Recorder::open(h.record, o.game, o.tps);
        if (!opened) {
            err << "dodgeball: " << opened.message() << "\n";
            return 2;
        }
        recorder = std::move(opened).value();
    }

    std::unique_ptr<Tracer> tracer;
    if (!h.trace.empty()) {
        auto opened = Tracer::open(h.trace);
        if (!opened) {
            err << "dodgeball: " << opened.message() << "\n";
            return 2;
        }
        tracer = std::move(opened).value();
    }

    agent::PlayStats stats;
    std::int64_t t = 0;
    const std::int64_t limit = ticks.value_or(std::int64_t{1} << 62);
    int stoppedBy = 0;
    const StopSignals signals; // after the script is read: a read of stdin stays interruptible
    std::optional<std::string> botError; // a bad bot stops the run; the save is still written
    agent::TickDriver driver(world, *player, npc, &learner);
    driver.setTraining(o.trainTicks);
    driver.setObserver(
        [&](const core::World&, const agent::Commands& cmds, const core::TickEvents& ev) {
            if (recorder) {
                recorder->add(cmds[0], cmds[1]);
            }
            stats.add(ev);
        });
    try {
        for (; t < limit; ++t) {
            if ((stoppedBy = signals.received()) != 0) {
                break;
            }
            if (world.matchOver) {
                if (!ticks) {
                    break; // no --ticks: the run is one match
                }
                driver.startNextMatch();
            }
            const agent::Tick tick = driver.tick();
            if (tracer) {
                tracer->add(world, tick.commands, learner);
            }
            if (saves) {
                saves->autosaveIfDue(learner, world.tick); // --autosave, as in the game
            }
            if (!ticks && world.matchOver) {
                ++t;
                break;
            }
        }
    } catch (const control::BotError& e) {
        botError = e.what();
        player.reset(); // end the bots' processes now
        botNpc.reset();
    }
    if (tracer) {
        tracer->flush();
        if (!tracer->good()) {
            err << "dodgeball: --trace: writing '" << h.trace << "' failed\n";
            return 1;
        }
    }
    if (recorder) {
        if (const core::Status finished = recorder->finish(); !finished) {
            err << "dodgeball: " << finished.message() << "\n";
            return 1;
        }
    }

    if (saves) {
        if (const core::Status error = saves->saveNow(learner, world.tick); !error) {
            if (botError) {
                err << "dodgeball: " << *botError << "\n";
            }
            err << "dodgeball: " << error.message() << "\n";
            return 1;
        }
    }
    if (botError) {
        err << "dodgeball: " << *botError << "\n";
        if (saves) {
            err << "dodgeball: what was learned until then is saved in " << h.save << "\n";
        }
        return 2;
    }

    nlohmann::ordered_json j;
    j["program"] = "dodgeball";
    j["version"] = kVersion;
    j["seed"] = o.game.seed;
    j["config"] = configJson(o);
    j["ticks"] = t;
    j["matches_finished"] = stats.matches;
    j["match"] = world.match;
    j["match_over"] = world.matchOver;
    j["winner"] = world.winner == core::kPlayer ? "player"
                  : world.winner == core::kNpc  ? "npc"
                                                : "none";
    j["score"] = {{"player", world.chars[0].score}, {"npc", world.chars[1].score}};
    j["thrown"] = {{"player", stats.thrown[0]}, {"npc", stats.thrown[1]}};
    j["hits"] = {{"player", stats.hitsTaken[1]}, {"npc", stats.hitsTaken[0]}};
    j["hits_taken"] = {{"player", stats.hitsTaken[0]}, {"npc", stats.hitsTaken[1]}};
    j["npc"] = {{"driver",
                 botNpc        ? std::string(botNpc->name())
                 : scriptedNpc ? "script"
                               : "learner"},
                {"mode", agent::modeName(learner.effectiveMode())},
                {"observations", learner.observations()},
                {"has_policy", learner.hasPolicy()}};
    j["final"] = {{"player", {world.chars[0].pos.x, world.chars[0].pos.y}},
                  {"npc", {world.chars[1].pos.x, world.chars[1].pos.y}},
                  {"balls", world.balls.size()},
                  {"rng", world.rng.state()}};
    if (stoppedBy != 0) {
        j["stopped_by"] = signalName(stoppedBy); // only then: normal output is unchanged
    }
    out << j.dump(2) << "\n";
    out.flush();
    if (!out) {
        err << "dodgeball: cannot write the summary: " << std::strerror(errno) << "\n";
        return 1;
    }
    return 0;
}

} // namespace dodge::app
