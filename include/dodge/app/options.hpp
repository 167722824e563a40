/** Command-line options shared by play, headless runs and experiments (CLI11). */
#pragma once

#include "dodge/agent/agent_config.hpp"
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
    std::string state = "ego";
    std::string modeName = "mdp";
    std::string observe = "both";
    std::string zoneRecord = "auto";
    std::string egoRecord = "tick";
    std::string alpha = "auto";
    std::string imitation = "auto";
    std::string policy = "auto";
    bool noFallback = false;

    /** The options given explicitly on the command line (they beat script directives):
     *  gameFlags[i] is the flag of core::kGameSettings[i] (nullptr: it has none). */
    std::array<CLI::Option*, core::kGameSettingCount> gameFlags{};
    CLI::Option* tpsOpt = nullptr;
    /** Learner settings that change freely with a save (the counts do not depend on them). */
    CLI::Option* gammaOpt = nullptr;
    CLI::Option* alphaOpt = nullptr;
    CLI::Option* imitationOpt = nullptr;
    CLI::Option* mistakesOpt = nullptr;
    /** Which free settings were given on the command line: set by finalize() while the CLI::App
     *  (which owns the Option objects above) is alive; read later, when it may be gone. */
    bool gammaGiven = false;
    bool alphaGiven = false;
    bool imitationGiven = false;
    bool mistakesGiven = false;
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
/** Turn raw flag strings into config values and check cross-flag rules (zones vs arena).
 *  Returns an error message naming the flag, or nullopt. */
std::optional<std::string> finalize(GameOptions& o);

} // namespace dodge::app
