/** Loading a save from disk (with the backup fallback) and matching it to the requested game. */
#pragma once

#include "dodge/core/result.hpp"
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_data.hpp"
#include "dodge/persist/save_error.hpp"

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace dodge::persist {

/** What a game asks for: the arena and the learner's settings (from the command line). */
struct SaveConfig {
    core::GameConfig game;
    agent::AgentConfig agent;
};

/** A save read from disk. */
struct LoadedSave {
    SaveData data;
    FrameInfo frame;
    std::string from;        ///< the file actually read: the path, or its backup
    bool fromBackup = false; ///< the path was missing and PATH.bak was read instead
};

/**
 * Read and decode `path`. When `path` does not exist but PATH.bak does (a crash inside the one
 * window where the backup rename leaves no file at PATH), PATH.bak is read instead. Errors:
 * SaveProblem::Missing when neither exists, otherwise the decoder's problem on the file read,
 * with a hint that names a loadable backup when there is one. Never writes anything.
 */
std::variant<LoadedSave, SaveError> loadSave(const std::string& path);

/**
 * The shape check: a save fits a game when the arena (size and obstacle layout), the state design
 * (paper or ego), the zones and the ego opponent features are the same. Returns a Mismatch error
 * naming both sides and the flags that would match the save, or nullopt.
 */
std::optional<SaveError>
checkShape(const std::string& path, const SaveData& saved, const SaveConfig& requested);

/**
 * The learner settings where the save (which wins: its counts and policy were made with them)
 * differs from the request, as "gamma 0.95 (asked 0.9)"; empty when none differ.
 */
std::vector<std::string> keptSettings(const agent::AgentConfig& saved,
                                      const agent::AgentConfig& requested);

/**
 * The pre-reset backups (one scheme for X, --new and --new over a save that failed to load; see
 * docs/SAVES.md): before learning is reset, the save as it was is copied to
 * NAME.before-reset-STAMP.dbsave (NAME = the path without ".dbsave", STAMP = UTC
 * "YYYYMMDD-HHMMSS", "-2"... for a second reset within a second), and with `withBackup` PATH.bak
 * to NAME.before-reset-STAMP.bak.dbsave. Autosave never touches these names (it rotates only
 * PATH.bak); the last kKeptResets resets are kept, older ones removed. Returns the files written,
 * or the error (then the caller must not reset).
 */
inline constexpr std::size_t kKeptResets = 3;
core::Result<std::vector<std::string>>
keepBeforeReset(const std::string& path, std::int64_t utcSeconds, bool withBackup);
std::string resetBackupPath(const std::string& path, const std::string& stamp, bool ofBackup);
/** A stamp for a reset at utcSeconds not yet used by a backup of `path`. */
std::string resetStamp(const std::string& path, std::int64_t utcSeconds);
/** The existing pre-reset backups of `path`, sorted (oldest first). */
std::vector<std::string> resetBackups(const std::string& path);
/** Keep the `keep` newest resets' backups of `path`, remove the others. */
void pruneResetBackups(const std::string& path, std::size_t keep);

/** "25x15, 6 obstacles, seed 1". */
std::string describeArena(const core::GameConfig& game);
/** The hint for a file that is not a save: it is left alone, and --new does not replace it. */
std::string notASaveHint();
/** Shortest round-trip text of a double. */
std::string formatNumber(double v);

} // namespace dodge::persist
