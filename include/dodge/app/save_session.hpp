/** SaveSession: the game's save for one run: lock, load or start fresh, save now, autosave. */
#pragma once

#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/options.hpp"
#include "dodge/core/result.hpp"
#include "dodge/persist/save_error.hpp"
#include "dodge/persist/save_lock.hpp"
#include "dodge/persist/save_store.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace dodge::app {

/** UTC seconds since 1970; saves are stamped with it (tests pass a fixed clock). */
using SaveClock = std::function<std::int64_t()>;
std::int64_t systemUtcSeconds();

/**
 * Where the save lives without --save: `<project>/saves/default.dbsave` when the project folder
 * the game was built from (DODGE_SOURCE_DIR) still has its `saves/` folder, i.e. when run from
 * the build tree; otherwise (installed) `$XDG_DATA_HOME/dodgeball/default.dbsave` when
 * XDG_DATA_HOME is an absolute path, else `$HOME/.local/share/dodgeball/default.dbsave`, else
 * `default.dbsave` in the current folder.
 */
std::string defaultSavePath();
/** defaultSavePath() with its inputs given (for tests); null / empty strings mean unset. */
std::string
defaultSavePathFor(std::string_view sourceDir, const char* xdgDataHome, const char* home);

/**
 * `dodgeball save info PATH`: the save's metadata (versions, times, observations, configuration,
 * per level the states, nonzeros and whether a policy is stored) on `out`. Reads PATH.bak when
 * PATH is missing, and says so. Returns 0, or 2 with "dodgeball: PATH: ..." on `err`.
 */
int runSaveInfo(const std::string& path, std::ostream& out, std::ostream& err);

/** Options of `dodgeball mdp export`. */
struct MdpExportOptions {
    std::string save;           ///< --save PATH (required)
    std::string output = "-";   ///< -o FILE; "-" = stdout
    std::string level = "zone"; ///< --level zone|ego
    bool force = false;         ///< --force: -o may replace a save
};

/**
 * `dodgeball mdp export`: persist::exportMdp() of one level to `output` (or `out`). Returns 0;
 * 2 on a bad save, a level the save does not have, or an `output` that is a save (the one
 * exported, its backup, or any file with a save's magic) without `force`; 1 when writing fails.
 */
int runMdpExport(const MdpExportOptions& options, std::ostream& out, std::ostream& err);

/**
 * One run's save. open() takes the lock (held until destruction), sweeps orphaned temp files and
 * loads the save (or starts fresh); saveNow() writes synchronously; autosave() captures the NPC on
 * the calling thread (O(nnz + S * A) copies, no I/O) and leaves compression and the atomic write
 * to a background thread: one write in flight at a time, and a newer snapshot replaces one still
 * waiting, so the latest wins and the game never waits for the disk. A write error leaves the
 * previous save in place and is reported (play goes on).
 *
 * Settings: the arena and the state design must match the save (else a Mismatch error); the
 * free settings (FreeSettings: the WithSave::Free rows of agent/agent_settings.hpp: gamma,
 * prior, imitation, mistakes) given explicitly replace the
 * save's (a saved policy is re-solved); the other learner settings are taken from the save,
 * since its counts were made with them, and the ones that differ from the request are listed in
 * the notes.
 */
/**
 * The learner settings a save does not pin (issue 12): its counts do not depend on them, so a
 * value given on the command line replaces the save's, and a saved policy is re-solved from the
 * saved counts. Unset: the save's value, silently.
 */
struct FreeSettings {
    agent::AgentConfig values; ///< the values asked for
    /** asked[i]: row i of agent::kAgentSettings (a WithSave::Free row) was given explicitly. */
    std::array<bool, agent::kAgentSettingCount> asked{};
    /** The settings given explicitly in `options` (their CLI::Option counts). */
    static FreeSettings given(const GameOptions& options);
};

class SaveSession {
public:
    struct [[nodiscard]] Result {
        std::unique_ptr<SaveSession> session;    ///< null on error
        std::unique_ptr<agent::LearningNpc> npc; ///< the restored or fresh NPC; null on error
        std::optional<persist::SaveError> error;
        /** Lines worth telling the player, e.g. "loaded the backup ..."; no "dodgeball: ". */
        std::vector<std::string> notes;
        bool loaded = false; ///< the NPC was restored from a save (not fresh)
        bool ok() const { return !error.has_value(); }
        explicit operator bool() const { return ok(); }
    };

    /**
     * Lock `path`, then load it (PATH.bak if PATH is missing) or, with `fresh` (--new) or when no
     * save exists yet, build a fresh LearningNpc; the NPC is seeded with config.game.seed on
     * makeWorld(config.game)'s arena. Creates the save's folder when missing; a symlinked path is
     * followed (path() is then the link's target). On error nothing is written, the lock is
     * released, and the bad file is left as it was; the caller prints "dodgeball: " +
     * error->message() and exits 2. With `fresh`, an existing save is kept as PATH.bak by the
     * first write.
     */
    static Result open(const std::string& path,
                       const persist::SaveConfig& config,
                       bool fresh,
                       SaveClock clock = systemUtcSeconds,
                       const FreeSettings& free = {});
    /** The same, from finalized command-line options. */
    static Result open(const std::string& path,
                       const GameOptions& options,
                       bool fresh,
                       SaveClock clock = systemUtcSeconds);

    SaveSession(const SaveSession&) = delete;
    SaveSession& operator=(const SaveSession&) = delete;
    /** finish(), then the lock is released. */
    ~SaveSession();

    const std::string& path() const { return path_; }

    /**
     * Write the NPC's state now (on quit, SIGTERM, SIGHUP). `tick` is the game's tick, stored as
     * metadata. Waits for a background write in flight; drops a waiting autosave (this one is
     * newer). Fails with the message ("PATH: saving failed: cannot write PATH.tmp.x1y2z3: No
     * space left on device; the previous save is untouched").
     */
    core::Status saveNow(const agent::LearningNpc& npc, std::int64_t tick);
    /**
     * Before X resets the learning: write the NPC's state as it is now to the named pre-reset
     * backup (persist::keepBeforeReset's scheme: NAME.before-reset-STAMP.dbsave, the last 3
     * kept, never rotated by autosave). The backup's name; on error (then do not reset) nothing
     * is left behind.
     */
    core::Result<std::string> backupBeforeReset(const agent::LearningNpc& npc, std::int64_t tick);
    /** Queue a background write of the NPC's state as it is now. */
    void autosave(const agent::LearningNpc& npc, std::int64_t tick);
    /**
     * autosave() when the interval (setAutosaveInterval, default 60 s of steady time since the
     * last save) has passed and the NPC changed since the last snapshot. Returns true when a
     * snapshot was queued. Cheap when not due: call it every tick.
     */
    bool autosaveIfDue(const agent::LearningNpc& npc, std::int64_t tick);
    /** Seconds between autosaves; <= 0 turns autosaveIfDue() off. */
    void setAutosaveInterval(double seconds);
    /** The last background write failed (until one succeeds): quitting may lose learning. */
    bool lastWriteFailed() const;
    /** After a successful saveNow() (q retrying a failed save): quitting loses nothing now. */
    void clearWriteFailed();
    /** The message of a failed background write, once; ok when none failed since. */
    core::Status takeError();
    /** Wait for the background writer to finish its queue and stop it; then takeError(). */
    core::Status finish();
    /** Successful writes so far (both kinds). */
    std::uint64_t writes() const;

private:
    struct Snapshot {
        std::uint64_t seq = 0;
        std::string payload; ///< encodePayload() output; framed and deflated by the writer
    };
    /** What changes when the NPC learns: compared to skip autosaves of an idle game. */
    struct Fingerprint {
        std::int64_t ticks = -1;
        std::uint64_t observations = 0;
        std::int64_t zoneSolvedTick = -1; ///< -1: no policy
        std::uint64_t zoneSolvedObservations = 0;
        std::int64_t egoSolvedTick = -1;
        std::uint64_t egoSolvedObservations = 0;
        agent::AgentConfig config;
        bool operator==(const Fingerprint& o) const;
    };

    SaveSession(std::string path, core::GameConfig game, SaveClock clock, std::int64_t created);
    Snapshot snapshot(const agent::LearningNpc& npc, std::int64_t tick);
    core::Status write(const Snapshot& s);
    void writerLoop();
    static Fingerprint fingerprint(const agent::LearningNpc& npc);

    std::string path_;
    core::GameConfig game_;
    SaveClock clock_;
    std::int64_t created_ = 0;
    std::optional<persist::SaveLock> lock_;

    // Game thread only.
    std::uint64_t nextSeq_ = 1;
    std::chrono::steady_clock::duration interval_ = std::chrono::seconds(60);
    std::chrono::steady_clock::time_point lastAutosave_;
    Fingerprint lastFingerprint_;

    // Shared with the writer thread.
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::optional<Snapshot> pending_;
    core::Status error_;           ///< the last failed background write, until takeError()
    bool lastWriteFailed_ = false; ///< guarded by mutex_
    bool stop_ = false;
    std::thread writer_;

    // Serialises the file writes themselves (saveNow vs. the writer thread).
    std::mutex fileMutex_;
    std::uint64_t writtenSeq_ = 0; ///< guarded by fileMutex_
    std::uint64_t writes_ = 0;     ///< guarded by mutex_
};

} // namespace dodge::app
