/** Command-line options shared by play, headless runs and experiments (CLI11). */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/agent_settings.hpp"
#include "dodge/core/result.hpp"
#include "dodge/core/settings.hpp"
#include "dodge/core/world.hpp"

#include <CLI/CLI.hpp>
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace dodge::app {

/** Everything the game and the NPC are configured with, as parsed from flags. */
struct GameOptions {
    core::GameConfig game;
    agent::AgentConfig agent;
    agent::Mode mode = agent::Mode::Mdp;
    std::int64_t trainTicks = 600; ///< about a minute of play at 10 tps
    double tps = 10.0;
    double klThreshold = 0.02;          ///< online re-solve trigger (interactive play)
    std::int64_t minSolveInterval = 20; ///< ticks between two online re-solves

    // Raw flag values, turned into the fields above by finalize().
    std::string arena = "25x15";
    std::string modeName = "mdp";
    /** The text of each Choice and Auto learner flag (agent::kAgentSettings[i]): "auto",
     *  "greedy", "0.5"; parsed by finalize(). */
    std::array<std::string, agent::kAgentSettingCount> agentText = agentDefaultTexts();

    /** The options given explicitly on the command line (they beat script directives):
     *  gameFlags[i] is the flag of core::kGameSettings[i] (nullptr: it has none). */
    std::array<CLI::Option*, core::kGameSettingCount> gameFlags{};
    CLI::Option* tpsOpt = nullptr;
    /** agentFlags[i] is the flag of agent::kAgentSettings[i] (nullptr: it has none). */
    std::array<CLI::Option*, agent::kAgentSettingCount> agentFlags{};
    /** Which learner flags were given on the command line: set by finalize() while the CLI::App
     *  (which owns the Option objects above) is alive; read later, when it may be gone (the
     *  free settings of a save, agent::WithSave::Free). */
    std::array<bool, agent::kAgentSettingCount> agentGiven{};

    static std::array<std::string, agent::kAgentSettingCount> agentDefaultTexts();
};

/** Register the rules flags (--arena, --seed, --obstacles, ...) on `app`. */
void addGameFlags(CLI::App& app, GameOptions& o);
/** Register the learner's settings (--zones, --alpha, --gamma, --observe, rewards, ...) on `app`:
 *  shared by the game and `dodgeball experiment`. */
void addLearnerFlags(CLI::App& app, GameOptions& o);
/** Register the NPC flags of a game (--state, --mode, --train-ticks, the learner's settings,
 *  the online re-solve) on `app`. */
void addAgentFlags(CLI::App& app, GameOptions& o);
/** A CLI11 check that a number is finite (CLI::Range lets NaN through). */
extern const CLI::Validator kFinite;
/** Check a number flag against the learner setting `name`'s row (agent/agent_settings.hpp) as
 *  the learner flag is checked: finite, then the row's range. For a flag of another command that
 *  sets the same value (`mdp solve --gamma`, `experiment --fsm-mistakes`), so one range holds.
 *  A Real or Auto row without zeroOr (checked in finalize()). */
CLI::Option* checkAgentRange(CLI::Option* opt, std::string_view name);
/** Turn raw flag strings into config values and check cross-flag rules (zones vs arena).
 *  Fails with a message naming the flag. */
[[nodiscard]] core::Status finalize(GameOptions& o);

} // namespace dodge::app
