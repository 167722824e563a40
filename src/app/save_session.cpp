// SaveSession: lock, load or start fresh, synchronous and background writes.
#include "dodge/app/save_session.hpp"

#include "dodge/persist/atomic_file.hpp"
#include "dodge/persist/save_codec.hpp"

#include <array>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace dodge::app {

namespace fs = std::filesystem;

namespace {

/**
 * An existing, readable, non-empty regular file that does not start with the save magic: not a
 * save, so it must not get a lock file beside it (e.g. `--save /etc/passwd` would leave
 * passwd.lock, a name the system's account tools use) nor be replaced by --new. Anything else
 * (missing, unreadable, a save, an empty or short file) is left to the loader's own checks.
 */
bool existingNonSave(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    std::array<char, persist::kMagic.size()> head{};
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    const auto n = static_cast<std::size_t>(in.gcount());
    if (n == 0) {
        return false;
    }
    return std::memcmp(head.data(), persist::kMagic.data(), n) != 0;
}

} // namespace

std::int64_t systemUtcSeconds() {
    return static_cast<std::int64_t>(std::time(nullptr));
}

std::string
defaultSavePathFor(std::string_view sourceDir, const char* xdgDataHome, const char* home) {
    constexpr const char* kFile = "default.dbsave";
    if (!sourceDir.empty()) {
        std::error_code ec;
        const fs::path saves = fs::path(sourceDir) / "saves";
        if (fs::is_directory(saves, ec)) {
            return (saves / kFile).string();
        }
    }
    // The XDG spec: a relative XDG_DATA_HOME is invalid and must be ignored.
    if (xdgDataHome != nullptr && xdgDataHome[0] == '/') {
        return (fs::path(xdgDataHome) / "dodgeball" / kFile).string();
    }
    if (home != nullptr && home[0] != '\0') {
        return (fs::path(home) / ".local" / "share" / "dodgeball" / kFile).string();
    }
    return kFile;
}

std::string defaultSavePath() {
#ifdef DODGE_SOURCE_DIR
    const std::string_view source = DODGE_SOURCE_DIR;
#else
    const std::string_view source;
#endif
    return defaultSavePathFor(source, std::getenv("XDG_DATA_HOME"), std::getenv("HOME"));
}

SaveSession::SaveSession(std::string path,
                         core::GameConfig game,
                         SaveClock clock,
                         std::int64_t created)
    : path_(std::move(path)), game_(game), clock_(std::move(clock)), created_(created),
      lastAutosave_(std::chrono::steady_clock::now()) {}

SaveSession::Result SaveSession::open(const std::string& path,
                                      const GameOptions& options,
                                      bool fresh,
                                      SaveClock clock) {
    return open(path,
                persist::SaveConfig{options.game, options.agent},
                fresh,
                std::move(clock),
                FreeSettings::given(options));
}

FreeSettings FreeSettings::given(const GameOptions& o) {
    // The flags' "given" bits were taken by finalize(): the CLI::App may be gone by now.
    FreeSettings f;
    f.values = o.agent;
    for (std::size_t i = 0; i < agent::kAgentSettingCount; ++i) {
        f.asked[i] = o.agentGiven[i] && agent::kAgentSettings[i].withSave == agent::WithSave::Free;
    }
    return f;
}

SaveSession::Result SaveSession::open(const std::string& requestedPath,
                                      const persist::SaveConfig& config,
                                      bool fresh,
                                      SaveClock clock,
                                      const FreeSettings& free) {
    Result result;
    // A symlinked save is written where it points (replacing the link by a file would leave
    // the real save behind).
    std::string path = requestedPath;
    std::error_code linkError;
    for (int hops = 0; hops < 40 && fs::is_symlink(path, linkError); ++hops) {
        const fs::path target = fs::read_symlink(path, linkError);
        if (linkError) {
            break;
        }
        path = (target.is_absolute() ? target : fs::path(path).parent_path() / target).string();
    }
    if (!clock) {
        clock = systemUtcSeconds;
    }
    const fs::path folder = fs::path(path).parent_path();
    if (!folder.empty()) {
        std::error_code ec;
        fs::create_directories(folder, ec);
        if (ec) {
            result.error = persist::SaveError{persist::SaveProblem::Io,
                                              path,
                                              "cannot create the folder " + folder.string() + ": " +
                                                  ec.message(),
                                              "Pick another file with --save PATH."};
            return result;
        }
    }
    if (existingNonSave(path)) {
        result.error = persist::SaveError{
            persist::SaveProblem::NotASave, path, "not a dodgeball save", persist::notASaveHint()};
        return result;
    }
    auto locked = persist::SaveLock::acquire(path);
    if (auto* e = std::get_if<persist::SaveError>(&locked)) {
        result.error = std::move(*e);
        return result;
    }
    persist::SaveLock lock = std::move(std::get<persist::SaveLock>(locked));
    if (const int swept = persist::sweepTempFiles(path); swept > 0) {
        result.notes.push_back("removed " + std::to_string(swept) +
                               " unfinished temporary file(s) of " + path +
                               " left by an interrupted save");
    }

    const core::Arena arena = core::makeWorld(config.game).arena;
    std::int64_t created = clock();
    if (fresh) {
        std::error_code ec;
        if (fs::exists(path, ec) || fs::exists(persist::backupPath(path), ec)) {
            // The one backup scheme (docs/SAVES.md): a named copy autosave never rotates away.
            // When PATH does not load (corrupt, or missing), PATH.bak may be the only good copy:
            // keep it too.
            const persist::ReadResult r = persist::readWholeFile(path, persist::kMaxFileBytes);
            const bool good =
                r.status == persist::ReadResult::Status::Ok && persist::decodeFile(r.bytes).ok();
            auto kept = persist::keepBeforeReset(path, clock(), !good);
            if (!kept) {
                result.error = persist::SaveError{
                    persist::SaveProblem::Io,
                    path,
                    "cannot keep the old save before starting fresh: " + kept.message(),
                    "Nothing was changed. Free some space, or pick another file with --save PATH."};
                return result;
            }
            std::string line = "starting fresh (--new): the old save is kept as";
            const std::vector<std::string>& files = *kept;
            for (std::size_t i = 0; i < files.size(); ++i) {
                line += (i == 0 ? " " : " and ") + files[i];
            }
            result.notes.push_back(std::move(line));
        }
        result.npc = std::make_unique<agent::LearningNpc>(config.agent, arena, config.game.seed);
    } else {
        auto loaded = persist::loadSave(path);
        if (auto* e = std::get_if<persist::SaveError>(&loaded)) {
            if (e->kind != persist::SaveProblem::Missing) {
                result.error = std::move(*e);
                return result;
            }
            result.npc =
                std::make_unique<agent::LearningNpc>(config.agent, arena, config.game.seed);
        } else {
            persist::LoadedSave& save = std::get<persist::LoadedSave>(loaded);
            if (auto mismatch = persist::checkShape(save.from, save.data, config)) {
                result.error = std::move(*mismatch);
                return result;
            }
            if (save.fromBackup) {
                result.notes.push_back(path +
                                       " is missing (a save was interrupted): loaded the "
                                       "backup " +
                                       save.from);
            }
            // The free settings: the command line's when given, else the save's (no note).
            agent::AgentConfig asked = config.agent;
            agent::AgentConfig& use = save.data.agent;
            std::vector<std::string> changed;
            for (std::size_t i = 0; i < agent::kAgentSettingCount; ++i) {
                const agent::AgentSetting& s = agent::kAgentSettings[i];
                if (s.withSave != agent::WithSave::Free) {
                    continue;
                }
                if (free.asked[i] && !agent::sameAgentSetting(s, use, free.values)) {
                    changed.push_back(std::string(s.note.empty() ? s.name : s.note));
                    agent::copyAgentSetting(s, free.values, use);
                }
                agent::copyAgentSetting(s, use, asked);
            }
            const auto kept = persist::keptSettings(save.data.agent, asked);
            if (!kept.empty()) {
                std::string line = "keeping the save's learner settings:";
                for (std::size_t i = 0; i < kept.size(); ++i) {
                    line += (i == 0 ? " " : ", ") + kept[i];
                }
                line += " (start with --new to learn with the new ones)";
                result.notes.push_back(std::move(line));
            }
            created = save.data.meta.created;
            result.npc = persist::restore(save.data, arena, config.game.seed);
            if (!changed.empty()) {
                std::string line = "with this save: ";
                for (std::size_t i = 0; i < changed.size(); ++i) {
                    line += (i == 0 ? "" : ", ") + changed[i];
                }
                line += " as asked";
                if (result.npc->hasPolicy()) {
                    // Re-solve from the saved counts (they do not depend on these settings).
                    result.npc->computePolicy(save.data.meta.sessionTick);
                    line += "; policy re-solved from the saved counts";
                }
                result.notes.push_back(std::move(line));
            }
            result.loaded = true;
            if (!save.data.meta.upgraded.empty()) {
                result.notes.push_back(path + " was " + save.data.meta.upgraded);
                // Its policies were dropped (solved for an older state): solve again from what
                // is kept, so the NPC plays by what it learned from the first tick.
                result.npc->computePolicy(0);
            }
        }
    }
    result.session =
        std::unique_ptr<SaveSession>(new SaveSession(path, config.game, std::move(clock), created));
    result.session->lock_.emplace(std::move(lock));
    result.session->lastFingerprint_ = fingerprint(*result.npc);
    return result;
}

SaveSession::~SaveSession() {
    // Nowhere to report from here: a caller that wants the last background write's error calls
    // finish() (or saveNow()) first.
    static_cast<void>(finish());
    lock_.reset();
}

bool SaveSession::Fingerprint::operator==(const Fingerprint& o) const {
    return ticks == o.ticks && observations == o.observations &&
           zoneSolvedTick == o.zoneSolvedTick &&
           zoneSolvedObservations == o.zoneSolvedObservations && egoSolvedTick == o.egoSolvedTick &&
           egoSolvedObservations == o.egoSolvedObservations &&
           persist::sameAgentConfig(config, o.config);
}

SaveSession::Fingerprint SaveSession::fingerprint(const agent::LearningNpc& npc) {
    Fingerprint f;
    f.ticks = npc.ticksObserved();
    f.observations = npc.observations();
    if (const auto& zone = npc.zoneLevel().solved()) {
        f.zoneSolvedTick = zone->tickAtSolve;
        f.zoneSolvedObservations = zone->observationsAtSolve;
    }
    if (npc.egoLevel() != nullptr && npc.egoLevel()->solved()) {
        f.egoSolvedTick = npc.egoLevel()->solved()->tickAtSolve;
        f.egoSolvedObservations = npc.egoLevel()->solved()->observationsAtSolve;
    }
    f.config = npc.config();
    return f;
}

SaveSession::Snapshot SaveSession::snapshot(const agent::LearningNpc& npc, std::int64_t tick) {
    persist::SaveData data = persist::capture(npc, game_);
    data.meta.created = created_;
    data.meta.updated = clock_();
    data.meta.sessionTick = tick;
    lastFingerprint_ = fingerprint(npc);
    return Snapshot{nextSeq_++, persist::encodePayload(data)};
}

core::Status SaveSession::write(const Snapshot& s) {
    const std::lock_guard<std::mutex> file(fileMutex_);
    if (s.seq <= writtenSeq_) {
        return {}; // a newer snapshot is already on disk
    }
    const std::string bytes = persist::framePayload(s.payload);
    if (const core::Status w = persist::writeFileAtomic(path_, bytes); !w) {
        return core::Status::fail(path_ + ": saving failed: " + w.message());
    }
    writtenSeq_ = s.seq;
    const std::lock_guard<std::mutex> lock(mutex_);
    ++writes_;
    return {};
}

core::Status SaveSession::saveNow(const agent::LearningNpc& npc, std::int64_t tick) {
    Snapshot s = snapshot(npc, tick);
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        pending_.reset();
    }
    lastAutosave_ = std::chrono::steady_clock::now();
    return write(s);
}

void SaveSession::autosave(const agent::LearningNpc& npc, std::int64_t tick) {
    Snapshot s = snapshot(npc, tick);
    lastAutosave_ = std::chrono::steady_clock::now();
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        pending_ = std::move(s);
        stop_ = false;
        if (!writer_.joinable()) {
            writer_ = std::thread([this] { writerLoop(); });
        }
    }
    wake_.notify_one();
}

bool SaveSession::autosaveIfDue(const agent::LearningNpc& npc, std::int64_t tick) {
    if (interval_ <= std::chrono::steady_clock::duration::zero()) {
        return false;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - lastAutosave_ < interval_) {
        return false;
    }
    if (fingerprint(npc) == lastFingerprint_) {
        lastAutosave_ = now;
        return false;
    }
    autosave(npc, tick);
    return true;
}

void SaveSession::setAutosaveInterval(double seconds) {
    interval_ = seconds > 0 ? std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(seconds))
                            : std::chrono::steady_clock::duration::zero();
}

void SaveSession::writerLoop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        wake_.wait(lock, [this] { return pending_.has_value() || stop_; });
        if (!pending_) {
            return; // stopped with nothing left to write
        }
        Snapshot s = std::move(*pending_);
        pending_.reset();
        lock.unlock();
        core::Status e = write(s);
        lock.lock();
        lastWriteFailed_ = !e.ok();
        if (!e) {
            error_ = std::move(e);
        }
    }
}

void SaveSession::clearWriteFailed() {
    const std::lock_guard<std::mutex> lock(mutex_);
    lastWriteFailed_ = false;
}

bool SaveSession::lastWriteFailed() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return lastWriteFailed_;
}

core::Status SaveSession::takeError() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(error_, core::Status());
}

core::Status SaveSession::finish() {
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (writer_.joinable()) {
        writer_.join();
    }
    return takeError();
}

core::Result<std::string> SaveSession::backupBeforeReset(const agent::LearningNpc& npc,
                                                         std::int64_t tick) {
    Snapshot s = snapshot(npc, tick);
    const std::string bytes = persist::framePayload(s.payload);
    const std::lock_guard<std::mutex> file(fileMutex_);
    const std::string to =
        persist::resetBackupPath(path_, persist::resetStamp(path_, clock_()), false);
    if (const core::Status w = persist::writeFileAtomic(to, bytes, persist::BackupMode::None); !w) {
        return w;
    }
    persist::pruneResetBackups(path_, persist::kKeptResets);
    return to;
}

std::uint64_t SaveSession::writes() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return writes_;
}

} // namespace dodge::app
