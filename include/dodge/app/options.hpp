/** Command-line options shared by play, headless runs and experiments (CLI11). */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/agent_settings.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/core/result.hpp"
#include "dodge/core/settings.hpp"
#include "dodge/core/world.hpp"

#include <CLI/CLI.hpp>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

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

/**
 * The settings of a game run that belong to neither core::GameConfig nor agent::AgentConfig
 * (the NPC's mode, the training length), each described once as core/settings.hpp and
 * agent/agent_settings.hpp do for theirs: the game's flags (addAgentFlags), finalize(), the flag
 * of `dodgeball experiment` that sets the same value, and the headless JSON's "config" are
 * produced from kRunSettings, and the ranges below are their only bounds. The defaults are the
 * initialisers of GameOptions (and of the experiment's options). Neither is saved.
 */
enum class RunSettingType : std::uint8_t {
    Choice, ///< a name among `choices`: the flag's text (`text`), parsed by finalize() (`parse`)
    Ticks,  ///< a tick count (`ticks`) in lo..hi
};

/** Where a run setting appears (a bit set). */
enum RunSettingUse : unsigned {
    kRunGameFlag = 1u,       ///< a flag of the game (addAgentFlags)
    kRunExperimentFlag = 2u, ///< a flag of `dodgeball experiment` too, with `experimentHelp`
    kRunJson = 4u,           ///< in the headless JSON's "config"
};

struct RunSetting {
    std::string_view name{}; ///< --NAME
    RunSettingType type = RunSettingType::Ticks;
    std::string GameOptions::*text = nullptr;                    ///< Choice: the flag's raw text
    bool (*parse)(std::string_view, GameOptions&) = nullptr;     ///< Choice: store a name's value
    std::string_view (*valueName)(const GameOptions&) = nullptr; ///< Choice: the value's name
    std::string_view choices{}; ///< Choice: the flag's values, comma-separated, in help order
    std::int64_t GameOptions::*ticks = nullptr; ///< Ticks
    std::int64_t lo = 0, hi = 0;                ///< Ticks: the range
    std::string_view help{};                    ///< the game flag's help
    std::string_view experimentHelp{};          ///< kRunExperimentFlag: the experiment's help
    std::string_view json{};                    ///< key in the headless JSON's "config", or ""
    unsigned use = 0;
};

/** In the order of the game's flags and of the headless JSON. */
inline constexpr std::array kRunSettings{
    RunSetting{.name = "mode",
               .type = RunSettingType::Choice,
               .text = &GameOptions::modeName,
               .parse =
                   [](std::string_view t, GameOptions& o) {
                       const std::optional<agent::Mode> m = agent::parseMode(t);
                       if (m) {
                           o.mode = *m;
                       }
                       return m.has_value();
                   },
               .valueName = [](const GameOptions& o) { return agent::modeName(o.mode); },
               .choices = "fsm,mdp,mdp-fsm,hybrid",
               .help = "NPC mode once a policy exists: fsm, mdp, mdp-fsm, hybrid",
               .json = "mode",
               .use = kRunGameFlag | kRunJson},
    RunSetting{.name = "train-ticks",
               .type = RunSettingType::Ticks,
               .ticks = &GameOptions::trainTicks,
               .lo = 0,
               .hi = core::kMaxRunTicks,
               .help = "Ticks of FSM training before the policy is computed (0 = only by key)",
               .experimentHelp = "Training ticks (FSM drives, learner watches)",
               .json = "train_ticks",
               .use = kRunGameFlag | kRunExperimentFlag | kRunJson},
};

/** The row named `name` (exact), or nullptr. */
const RunSetting* findRunSetting(std::string_view name);
/** Register the Ticks row `name` (kRunExperimentFlag) on `dodgeball experiment`, storing into
 *  `ticks` (whose value is the default shown): the game flag's name and range, its own help. */
CLI::Option* addExperimentRunFlag(CLI::App& app, std::string_view name, std::int64_t& ticks);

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
