// Replayable recordings: the `#%` lines, loading them, and the replay driver (headless form).
#include "dodge/app/replay.hpp"

#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/budget.hpp"
#include "dodge/app/recorder.hpp"
#include "dodge/app/trace.hpp"
#include "dodge/control/script_controller.hpp"
#include "dodge/core/budget.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/persist/atomic_file.hpp"
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_data.hpp"
#include "dodge/version.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace dodge::app {

namespace {

namespace fs = std::filesystem;

std::vector<std::string> words(std::string_view line) {
    std::vector<std::string> out;
    std::istringstream in{std::string(line)};
    for (std::string w; in >> w;) {
        out.push_back(w);
    }
    return out;
}

bool parseInt(std::string_view s, std::int64_t& v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parseDouble(std::string_view s, double& v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

/** A path as one printable ASCII word run (the script's comment rule); informational only. */
std::string printable(std::string_view s) {
    std::string out(s);
    for (char& c : out) {
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) {
            c = '?';
        }
    }
    return out;
}

std::string readAll(const std::string& path, const std::string& what) {
    const std::uint64_t limit = inputByteLimit(core::kBytesPerScriptByte);
    persist::ReadResult r = persist::readInput(path, limit);
    switch (r.status) {
    case persist::ReadResult::Status::Ok:
        return std::move(r.bytes);
    case persist::ReadResult::Status::TooLarge:
        throw ReplayError(fmt::format("{} '{}': larger than {}, the most the memory budget allows "
                                      "(raise it with --max-memory)",
                                      what,
                                      path,
                                      formatBytes(limit)));
    case persist::ReadResult::Status::Missing:
    case persist::ReadResult::Status::Error:
        break;
    }
    throw ReplayError(fmt::format("{} '{}': cannot read: {}", what, path, r.error));
}

} // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const char c : bytes) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ULL;
    }
    return h;
}

core::Status beginReplayRecording(Recorder& recorder,
                                  const std::string& recordPath,
                                  const Session& session,
                                  bool npcIsLearner,
                                  const std::string& savePath) {
    persist::SaveData data = persist::capture(*session.npc(), session.options().game);
    data.meta.created = 0; // the same learner gives the same bytes
    data.meta.updated = 0;
    data.meta.sessionTick = session.world().tick;
    const std::string bytes = persist::encodeFile(data);
    const std::string startPath = recordPath + ".start.dbsave";
    {
        std::ofstream out(startPath, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.flush();
        if (!out) {
            return core::Status::fail(
                fmt::format("--record: cannot write the start save '{}': {} (the recording "
                            "replays only its commands: --headless --script)",
                            startPath,
                            std::strerror(errno)));
        }
    }
    const Session::Options& o = session.options();
    recorder.event(fmt::format("replay {}", kReplayVersion));
    RunOptions run = o;
    run.mode = session.npc()->mode();
    std::string line = "session";
    for (const RunSetting& s : kRunSettings) {
        if ((s.use & kRunSession) != 0) {
            line += fmt::format(" {}={}", s.session, runSettingText(s, run));
        }
    }
    recorder.event(fmt::format("{} npc={}", line, npcIsLearner ? "learner" : "bot"));
    recorder.event(fmt::format("start {} fnv1a64={:016x} save={}",
                               printable(fs::path(startPath).filename().string()),
                               fnv1a64(bytes),
                               printable(savePath.empty() ? "-" : savePath)));
    if (!recorder.good()) {
        return core::Status::fail(fmt::format("--record: writing '{}' failed", recordPath));
    }
    return {};
}

Recording loadRecording(const std::string& path, const std::string& startSave) {
    Recording rec;
    rec.path = path;
    const std::string text = readAll(path, "replay");
    auto parsed = control::parseScript(text, path);
    if (!parsed) {
        throw ReplayError(parsed.error().message);
    }
    rec.script = std::make_shared<const control::Script>(std::move(parsed).script());

    int version = 0;
    bool haveSession = false;
    std::string startName;
    bool haveStart = false;
    std::size_t pos = 0;
    int lineNo = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string::npos) {
            end = text.size();
        }
        std::string_view line(text.data() + pos, end - pos);
        pos = end + 1;
        ++lineNo;
        if (!line.empty() && line.back() == '\r') {
            line.remove_suffix(1);
        }
        if (line.substr(0, 3) != "#% ") {
            continue;
        }
        const std::vector<std::string> w = words(line.substr(3));
        auto bad = [&](std::string_view what) {
            return ReplayError(fmt::format("{}:{}: {}: '{}'", path, lineNo, what, line));
        };
        if (w.empty()) {
            throw bad("an empty replay line");
        }
        if (version == 0) {
            std::int64_t v = 0;
            if (w.size() != 2 || w[0] != "replay" || !parseInt(w[1], v)) {
                throw bad("the first replay line must be '#% replay VERSION'");
            }
            if (v != kReplayVersion) {
                throw bad(fmt::format("replay format {} is not the one this build reads ({}); "
                                      "replay it with the dodgeball that recorded it",
                                      v,
                                      kReplayVersion));
            }
            version = static_cast<int>(v);
            continue;
        }
        if (w[0] == "session") {
            Session::Options& o = rec.options;
            for (std::size_t i = 1; i < w.size(); ++i) {
                const std::size_t eq = w[i].find('=');
                if (eq == std::string::npos) {
                    throw bad("expected KEY=VALUE");
                }
                const std::string key = w[i].substr(0, eq);
                const std::string value = w[i].substr(eq + 1);
                bool ok = true;
                const auto row = std::find_if(
                    kRunSettings.begin(), kRunSettings.end(), [&](const RunSetting& s) {
                        return (s.use & kRunSession) != 0 && s.session == key;
                    });
                if (row != kRunSettings.end()) {
                    ok = runSettingFromText(*row, value, o); // the flag's range
                } else if (key == "npc") {
                    ok = value == "learner" || value == "bot";
                    rec.npcIsLearner = value == "learner";
                } else {
                    throw bad(fmt::format("unknown session setting '{}'", key));
                }
                if (!ok) {
                    throw bad(fmt::format("bad value for '{}'", key));
                }
            }
            haveSession = true;
            continue;
        }
        if (w[0] == "start") {
            if (w.size() < 3 || w[2].substr(0, 8) != "fnv1a64=") {
                throw bad("expected 'start FILE fnv1a64=HASH save=PATH'");
            }
            startName = w[1];
            const std::string hex = w[2].substr(8);
            const auto r = std::from_chars(hex.data(), hex.data() + hex.size(), rec.startHash, 16);
            if (r.ec != std::errc() || r.ptr != hex.data() + hex.size() || hex.size() != 16) {
                throw bad("bad hash");
            }
            const std::size_t s = line.find(" save=");
            rec.fromSave = s == std::string_view::npos ? "" : std::string(line.substr(s + 6));
            haveStart = true;
            continue;
        }
        ReplayEvent e;
        if (!parseInt(w[0], e.tick) || e.tick < 0 || w.size() < 2) {
            throw bad("expected 'TICK EVENT'");
        }
        if (!rec.events.empty() && e.tick < rec.events.back().tick) {
            throw bad("the ticks go backwards");
        }
        const std::string& k = w[1];
        const std::size_t args = w.size() - 2;
        if (k == "mode" && args == 1 && agent::parseMode(w[2])) {
            e.kind = ReplayEvent::Kind::Mode;
            e.mode = *agent::parseMode(w[2]);
        } else if (k == "solve" && args == 0) {
            e.kind = ReplayEvent::Kind::Solve;
        } else if (k == "mistakes" && args == 1 && parseDouble(w[2], e.mistakes) &&
                   e.mistakes >= 0 && e.mistakes <= 1) {
            e.kind = ReplayEvent::Kind::Mistakes;
        } else if (k == "reset" && args == 0) {
            e.kind = ReplayEvent::Kind::Reset;
        } else if (k == "restart" && args == 0) {
            e.kind = ReplayEvent::Kind::Restart;
        } else if (k == "submit" && args == 0) {
            e.kind = ReplayEvent::Kind::Submit;
        } else if (k == "install" && args == 1 && parseInt(w[2], e.request)) {
            e.kind = ReplayEvent::Kind::Install;
        } else {
            throw bad("not a replay event");
        }
        rec.events.push_back(e);
    }
    if (version == 0) {
        throw ReplayError(fmt::format(
            "{}: a recording without the learner's events (format 1, commands only, as "
            "--headless --record and older versions write): replay its commands with "
            "'dodgeball --headless --script {}'; 'dodgeball replay' needs a recording of an "
            "interactive game (dodgeball --record FILE, replay format {})",
            path,
            path,
            kReplayVersion));
    }
    if (!haveSession || !haveStart) {
        throw ReplayError(fmt::format("{}: the '#% session' or '#% start' line is missing", path));
    }
    if (!startSave.empty()) {
        rec.startPath = startSave;
    } else {
        rec.startPath = (fs::path(path).parent_path() / startName).string();
    }
    rec.startBytes = readAll(rec.startPath, "replay: the start save");
    const std::uint64_t h = fnv1a64(rec.startBytes);
    if (h != rec.startHash) {
        throw ReplayError(fmt::format(
            "replay: the start save '{}' (fnv1a64 {:016x}) is not the one '{}' started from "
            "('{}', fnv1a64 {:016x}, a snapshot of {})",
            rec.startPath,
            h,
            path,
            startName,
            rec.startHash,
            rec.fromSave));
    }
    control::applyDirectives(rec.script->directives(), rec.options.game);
    return rec;
}

SolveSchedule::SolveSchedule(const std::vector<ReplayEvent>& events) {
    for (const ReplayEvent& e : events) {
        if (e.kind == ReplayEvent::Kind::Submit) {
            submits_.insert(e.tick);
        } else if (e.kind == ReplayEvent::Kind::Install) {
            installs_[e.tick] = e.request;
        }
    }
}

std::optional<std::int64_t> SolveSchedule::installAt(std::int64_t tick) const {
    const auto it = installs_.find(tick);
    if (it == installs_.end()) {
        return std::nullopt;
    }
    return it->second;
}

void SolveSchedule::hold(std::int64_t request, agent::BackgroundSolver::Result result) {
    held_[request] = std::move(result);
}

agent::BackgroundSolver::Result SolveSchedule::takeHeld(std::int64_t request) {
    const auto it = held_.find(request);
    if (it == held_.end()) {
        throw ReplayError(fmt::format("the recording installs the background solve of tick {}, "
                                      "which the replay did not make: it departs from the "
                                      "recording",
                                      request));
    }
    agent::BackgroundSolver::Result r = std::move(it->second);
    held_.erase(it);
    return r;
}

/** The learner drives the NPC, as in the recorded game; its command is checked each tick. */
class Replay::CheckedNpc final : public control::Controller {
public:
    CheckedNpc(agent::LearningNpc& learner, std::shared_ptr<const control::Script> script)
        : learner_(learner), recorded_(std::move(script)) {}
    core::Command decide(const core::World& world, int self) override {
        const core::Command c = learner_.decide(world, self);
        const core::Command r = recorded_.decide(world, self);
        if (!(c == r) && mismatch_.empty()) {
            mismatch_ = fmt::format("at tick {} the NPC chose '{}', the recording says '{}'",
                                    world.tick + 1,
                                    control::ScriptWriter::formatCommand(c),
                                    control::ScriptWriter::formatCommand(r));
        }
        return c;
    }
    std::string_view name() const override { return "learner"; }
    void reset() override {} // the session resets the learner itself
    const std::string& mismatch() const { return mismatch_; }

private:
    agent::LearningNpc& learner_;
    control::ScriptController recorded_;
    std::string mismatch_;
};

Replay::Replay(const Recording& recording) : recording_(recording), schedule_(recording.events) {
    persist::DecodeResult d = persist::decodeFile(recording.startBytes);
    if (!d.ok()) {
        throw ReplayError(
            fmt::format("replay: the start save '{}': {}", recording.startPath, d.problem));
    }
    const core::World w = core::makeWorld(recording.options.game);
    std::unique_ptr<agent::LearningNpc> npc =
        persist::restore(*d.data, w.arena, recording.options.game.seed);
    session_ = std::make_unique<Session>(recording.options, std::move(npc));
    session_->setPlayer(std::make_unique<control::ScriptController>(recording.script));
    if (recording.npcIsLearner) {
        auto checker = std::make_unique<CheckedNpc>(*session_->npc(), recording.script);
        checker_ = checker.get();
        session_->setNpcDriver(std::move(checker));
    } else {
        session_->setNpcDriver(std::make_unique<control::ScriptController>(recording.script));
    }
    session_->setSolveSchedule(&schedule_);
}

Replay::~Replay() = default;

void Replay::applyEvents() {
    const auto& events = recording_.events;
    const std::int64_t tick = session_->world().tick;
    for (; next_ < events.size() && (tail_ || events[next_].tick <= tick); ++next_) {
        const ReplayEvent& e = events[next_];
        if (e.tick < tick && !tail_) {
            throw ReplayError(
                fmt::format("{}: an event of tick {} was not reached (the replay is at tick {})",
                            recording_.path,
                            e.tick,
                            tick));
        }
        switch (e.kind) {
        case ReplayEvent::Kind::Mode:
            session_->npc()->setMode(e.mode);
            break;
        case ReplayEvent::Kind::Solve:
            session_->solve();
            break;
        case ReplayEvent::Kind::Mistakes:
            session_->npc()->mutableConfig().mistakes = e.mistakes;
            break;
        case ReplayEvent::Kind::Reset:
            session_->resetLearning();
            break;
        case ReplayEvent::Kind::Restart:
            session_->startNextMatch();
            break;
        case ReplayEvent::Kind::Submit:
        case ReplayEvent::Kind::Install:
            break; // the session's solve schedule
        }
    }
}

bool Replay::step() {
    if (finished()) {
        if (!tail_) {
            tail_ = true;
            applyEvents();
        }
        return false;
    }
    applyEvents();
    if (session_->world().matchOver) {
        throw ReplayError(fmt::format("{}: the match is over at tick {} and the recording goes "
                                      "on without a restart",
                                      recording_.path,
                                      session_->world().tick));
    }
    session_->tick();
    ++played_;
    if (checker_ != nullptr && !checker_->mismatch().empty()) {
        throw ReplayError(fmt::format("{}: the replay departs from the recording: {}",
                                      recording_.path,
                                      checker_->mismatch()));
    }
    return true;
}

int runReplayHeadless(const ReplayOptions& o, std::ostream& out, std::ostream& err) {
    std::optional<Recording> rec;
    try {
        rec.emplace(loadRecording(o.file, o.save));
    } catch (const ReplayError& e) {
        err << "dodgeball: " << e.what() << "\n";
        return 2;
    }
    std::unique_ptr<Tracer> tracer;
    if (!o.trace.empty()) {
        auto opened = Tracer::open(o.trace);
        if (!opened) {
            err << "dodgeball: " << opened.message() << "\n";
            return 2;
        }
        tracer = std::move(opened).value();
    }
    std::int64_t installs = 0;
    for (const ReplayEvent& e : rec->events) {
        installs += e.kind == ReplayEvent::Kind::Install ? 1 : 0;
    }
    try {
        Replay replay(*rec);
        if (tracer) {
            replay.session().setTracer(tracer.get());
        }
        while (replay.step()) {
        }
        if (tracer) {
            tracer->flush();
            if (!tracer->good()) {
                err << "dodgeball: --trace: writing '" << o.trace << "' failed\n";
                return 1;
            }
        }
        const core::World& w = replay.session().world();
        const agent::LearningNpc& npc = *replay.session().npc();
        nlohmann::ordered_json j;
        j["program"] = "dodgeball";
        j["version"] = kVersion;
        j["recording"] = o.file;
        j["ticks"] = replay.played();
        j["tick"] = w.tick;
        j["match"] = w.match;
        j["score"] = {{"player", w.chars[0].score}, {"npc", w.chars[1].score}};
        j["final"] = {{"player", {w.chars[0].pos.x, w.chars[0].pos.y}},
                      {"npc", {w.chars[1].pos.x, w.chars[1].pos.y}},
                      {"rng", w.rng.state()}};
        j["npc"] = {{"mode", agent::modeName(npc.mode())},
                    {"observations", npc.observations()},
                    {"has_policy", npc.hasPolicy()},
                    {"mistakes", npc.config().mistakes}};
        const std::string hash = policyHash(npc);
        j["policy"] = hash == "null" ? nlohmann::ordered_json()
                                     : nlohmann::ordered_json(hash.substr(1, hash.size() - 2));
        j["background_solves_installed"] = installs;
        out << j.dump(2) << "\n";
    } catch (const ReplayError& e) {
        err << "dodgeball: " << e.what() << "\n";
        return 1;
    }
    return 0;
}

} // namespace dodge::app
