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

/**
 * The values of the run settings (kRunSettings below): the settings of a game run that belong to
 * neither core::GameConfig nor agent::AgentConfig and are not saved. GameOptions (the flags) and
 * Session::Options (what a session and a recording's session line hold) both derive from it, so
 * one row reaches the value in either. Each member starts at its row's default.
 */
struct RunOptions {
    RunOptions(); ///< every member at its row's default (kRunSettings)

    agent::Mode mode{};
    std::int64_t trainTicks = 0; ///< FSM training ticks before the first policy
    double tps = 0;              ///< ticks per second (and for showing ages in seconds)
    /** Re-solve on a worker thread when the model has moved by klThreshold (D, see
     *  learning::ModelDivergence), at most every minSolveInterval ticks. Off: solve only on
     *  the training deadline and the key, on the game thread. Not a flag: the game plays with
     *  it on (playSessionOptions), a Session a test builds without. */
    bool background = false;
    double klThreshold = 0;            ///< online re-solve trigger (interactive play)
    std::int64_t minSolveInterval = 0; ///< ticks between two online re-solves
};

/** Everything the game and the NPC are configured with, as parsed from flags. */
struct GameOptions : RunOptions {
    GameOptions(); ///< the run settings' flag texts at their rows' defaults

    core::GameConfig game;
    agent::AgentConfig agent;

    // Raw flag values, turned into the fields above by finalize().
    std::string arena = "25x15";
    std::string modeName; ///< the --mode row's text
    /** The text of each Choice and Auto learner flag (agent::kAgentSettings[i]): "auto",
     *  "greedy", "0.5"; parsed by finalize(). */
    std::array<std::string, agent::kAgentSettingCount> agentText = agentDefaultTexts();

    /** The options given explicitly on the command line (they beat script directives):
     *  gameFlags[i] is the flag of core::kGameSettings[i] (nullptr: it has none). */
    std::array<CLI::Option*, core::kGameSettingCount> gameFlags{};
    CLI::Option* tpsOpt = nullptr; ///< the --tps row's flag (RunSetting::given)
    /** agentFlags[i] is the flag of agent::kAgentSettings[i] (nullptr: it has none). */
    std::array<CLI::Option*, agent::kAgentSettingCount> agentFlags{};
    /** Which learner flags were given on the command line: set by finalize() while the CLI::App
     *  (which owns the Option objects above) is alive; read later, when it may be gone (the
     *  free settings of a save, agent::WithSave::Free). */
    std::array<bool, agent::kAgentSettingCount> agentGiven{};

    static std::array<std::string, agent::kAgentSettingCount> agentDefaultTexts();
};

/**
 * The run settings (RunOptions), each described once as core/settings.hpp and
 * agent/agent_settings.hpp do for theirs: the game's flags (addGameFlags, addAgentFlags),
 * finalize(), the flags of `dodgeball experiment` that set the same value, the headless JSON's
 * "config", the recording's `#% session` line (written and read, replay.cpp) and every default
 * (RunOptions, the experiment's options) are produced from kRunSettings, and the ranges below are
 * their only bounds. Neither is saved.
 */
enum class RunSettingType : std::uint8_t {
    Choice, ///< a name among `choices`: the flag's text (`text`), parsed by finalize() (`parse`)
    Ticks,  ///< a tick count (`ticks`) in lo..hi
    Real,   ///< a finite number (`real`) in realLo..realHi
    Tps,    ///< ticks per second (`real`): core::parseTps's text (@tps's), realLo..realHi
    Bool,   ///< on or off (`flag`): 1 or 0 in the session line, no flag
};

/** Where a run setting appears (a bit set). */
enum RunSettingUse : unsigned {
    kRunNpcFlag = 1u,        ///< a flag of the game, before the learner's (addAgentFlags)
    kRunExperimentFlag = 2u, ///< a flag of `dodgeball experiment` too, with `experimentHelp`
    kRunJson = 4u,           ///< in the headless JSON's "config"
    kRunRulesFlag = 8u,      ///< a flag after the rules' flags (addGameFlags: game, experiment)
    kRunOnlineFlag = 16u,    ///< a flag of the game, after the learner's (addAgentFlags)
    kRunSession = 32u,       ///< in a recording's `#% session` line, as `session`=VALUE
    kRunGameFlag = kRunNpcFlag | kRunRulesFlag | kRunOnlineFlag, ///< any flag of the game
};

struct RunSetting {
    std::string_view name{}; ///< --NAME
    RunSettingType type = RunSettingType::Ticks;
    std::string GameOptions::*text = nullptr;                   ///< Choice: the flag's raw text
    bool (*parse)(std::string_view, RunOptions&) = nullptr;     ///< Choice: store a name's value
    std::string_view (*valueName)(const RunOptions&) = nullptr; ///< Choice: the value's name
    std::string_view choices{};     ///< Choice: the flag's values, comma-separated, in help order
    std::string_view defaultText{}; ///< Choice: the default name
    std::int64_t RunOptions::*ticks = nullptr;  ///< Ticks (nullptr: the experiment's own only)
    std::int64_t lo = 0, hi = 0;                ///< Ticks: the range
    double RunOptions::*real = nullptr;         ///< Real, Tps
    double realLo = 0, realHi = 0;              ///< Real, Tps: the range
    bool RunOptions::*flag = nullptr;           ///< Bool
    double def = 0;                             ///< Ticks, Real, Tps, Bool (0 or 1): the default
    std::int64_t experimentDef = 0;             ///< kRunExperimentFlag: the experiment's default
    std::string_view help{};                    ///< the game flag's help
    std::string_view experimentHelp{};          ///< kRunExperimentFlag: the experiment's help
    std::string_view json{};                    ///< key in the headless JSON's "config", or ""
    std::string_view session{};                 ///< key in the recording's session line, or ""
    CLI::Option* GameOptions::*given = nullptr; ///< where the game flag is kept, if anywhere
    unsigned use = 0;
};

/** In the order of the game's flags (within each place), the headless JSON and the session
 *  line. */
inline constexpr std::array kRunSettings{
    RunSetting{.name = "mode",
               .type = RunSettingType::Choice,
               .text = &GameOptions::modeName,
               .parse =
                   [](std::string_view t, RunOptions& o) {
                       const std::optional<agent::Mode> m = agent::parseMode(t);
                       if (m) {
                           o.mode = *m;
                       }
                       return m.has_value();
                   },
               .valueName = [](const RunOptions& o) { return agent::modeName(o.mode); },
               .choices = "fsm,mdp,mdp-fsm,hybrid",
               .defaultText = "mdp",
               .help = "NPC mode once a policy exists: fsm, mdp, mdp-fsm, hybrid",
               .json = "mode",
               .session = "mode",
               .use = kRunNpcFlag | kRunJson | kRunSession},
    RunSetting{.name = "train-ticks",
               .type = RunSettingType::Ticks,
               .ticks = &RunOptions::trainTicks,
               .lo = 0,
               .hi = core::kMaxRunTicks,
               .def = 600, // about a minute of play at 10 tps
               .experimentDef = 20000,
               .help = "Ticks of FSM training before the policy is computed (0 = only by key)",
               .experimentHelp = "Training ticks (FSM drives, learner watches)",
               .json = "train_ticks",
               .session = "train",
               .use = kRunNpcFlag | kRunExperimentFlag | kRunJson | kRunSession},
    // The directive's parser (core::parseTps): the same digits and range as @tps.
    RunSetting{.name = "tps",
               .type = RunSettingType::Tps,
               .real = &RunOptions::tps,
               .realLo = core::kMinTps,
               .realHi = core::kMaxTps,
               .def = 10,
               .help = "Ticks per second",
               .session = "tps",
               .given = &GameOptions::tpsOpt,
               .use = kRunRulesFlag | kRunSession},
    RunSetting{.name = "background",
               .type = RunSettingType::Bool,
               .flag = &RunOptions::background,
               .def = 0,
               .session = "background",
               .use = kRunSession},
    RunSetting{.name = "kl-threshold",
               .type = RunSettingType::Real,
               .real = &RunOptions::klThreshold,
               .realLo = 0.0,
               .realHi = 1e9,
               .def = 0.02,
               .help = "Play: re-solve in the background when the model's divergence D reaches "
                       "this",
               .session = "kl",
               .use = kRunOnlineFlag | kRunSession},
    RunSetting{.name = "min-solve-interval",
               .type = RunSettingType::Ticks,
               .ticks = &RunOptions::minSolveInterval,
               .lo = 1,
               .hi = core::kMaxRunTicks,
               .def = 20,
               .help = "Play: ticks between two background re-solves",
               .session = "interval",
               .use = kRunOnlineFlag | kRunSession},
    RunSetting{.name = "eval-ticks",
               .type = RunSettingType::Ticks,
               .lo = 1,
               .hi = core::kMaxRunTicks,
               .experimentDef = 20000,
               .experimentHelp = "Evaluation ticks per condition",
               .use = kRunExperimentFlag},
};

/** The row named `name` (exact), or nullptr. */
constexpr const RunSetting* findRunSetting(std::string_view name) {
    for (const RunSetting& s : kRunSettings) {
        if (s.name == name) {
            return &s;
        }
    }
    return nullptr;
}
/** The experiment's default of the kRunExperimentFlag row `name`. Looked up at run time: GCC 12
 *  refuses the lookup as a constant expression under -fsanitize=undefined (the pointer
 *  comparison), so a consteval version broke the sanitizer build. A name that is not an
 *  experiment row is a programming error: std::logic_error. */
std::int64_t experimentRunDefault(std::string_view name);
/** Store `text` as row `s`'s value in `o` if it is one the row takes (the session line's
 *  reading): the flag's range and, for Choice and Tps, the flag's parser; false if not. */
bool runSettingFromText(const RunSetting& s, std::string_view text, RunOptions& o);
/** Row `s`'s value in `o` as the session line writes it (runSettingFromText reads it back). */
std::string runSettingText(const RunSetting& s, const RunOptions& o);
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
