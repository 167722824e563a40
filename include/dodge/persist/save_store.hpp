/** Loading a save from disk (with the backup fallback) and matching it to the requested game. */
#pragma once

#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_data.hpp"
#include "dodge/persist/save_error.hpp"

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

/** "25x15, 6 obstacles, seed 1". */
std::string describeArena(const core::GameConfig& game);
/** The hint for a file that is not a save: it is left alone, and --new does not replace it. */
std::string notASaveHint();
/** Shortest round-trip text of a double. */
std::string formatNumber(double v);

} // namespace dodge::persist
