/**
 * The learner's settings, each described once: one row per saved AgentConfig value (name,
 * where it lives, type, range, default (the AgentConfig initialiser), help, the save minor that
 * introduced it, whether the learned counts depend on it, what a save does with it, and where it
 * appears). As core/settings.hpp does for GameConfig, the learner flags (app/options.cpp), the
 * save's agent block (persist/save_codec.cpp, encode and decode), sameAgentConfig and the
 * kept-settings note (persist/save_data.cpp, save_store.cpp), the free settings a save lets the
 * command line change (app/save_session.cpp), `save info`'s learner rows and the headless JSON's
 * "config" are all produced from kAgentSettings, and the ranges below are the only place a
 * learner setting's bounds are written (the save reader checks the same ranges as the flags).
 * The learner has no script directives (scripts set the game's rules only).
 *
 * Adding a learner setting is adding its AgentConfig field, its row here (a new saved row comes
 * last, with the new save minor: persist::kFormatMinor), and the learner code that uses it.
 */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/mdp_level.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dodge::agent {

/** How a value is held and written. */
enum class AgentSettingType : std::uint8_t {
    Int,    ///< an int (field `i`)
    Real,   ///< a finite double (field `r`)
    Bool,   ///< on / off, a flag without a value (field `b`)
    Auto,   ///< a number or `auto` (std::optional<double>, field `o`)
    Choice, ///< a name among `choices`, or `auto`; saved as its code (fields `code`, `setCode`)
};

/** What a save does with a setting the command line asks differently (issue 12). */
enum class WithSave : std::uint8_t {
    Shape,  ///< the counts' shape: a save made with another value is refused (persist::checkShape)
    Kept,   ///< the save's value is kept, and the "keeping the save's settings" note says so
    Free,   ///< the counts do not depend on it: a value given on the command line replaces the
            ///< save's (a saved policy is re-solved), with a note
    Silent, ///< the save's value is kept without a note (see the rows: not yet Free or Kept)
};

/** A bound another setting puts on a row, beyond the row's own range: each rule is written once,
 *  in agentSettingMax, which the flags (app::finalize) and the save reader both use. */
enum class CrossRule : std::uint8_t {
    None,
    FitsArena,      ///< Int: at most min(W, H), the zones a W x H arena holds (ZoneGrid)
    OptionNeedsEgo, ///< Choice: the top code (the option rule) only with the ego state
};

/** Where a setting appears (a bit set). */
enum AgentSettingUse : unsigned {
    kAgentFlag = 1u,     ///< a learner flag (the game and `dodgeball experiment`)
    kAgentGameFlag = 2u, ///< a flag of the game only (registered by addAgentFlags)
    kAgentSave = 4u,     ///< stored in a save's agent block, compared by sameAgentConfig
    kAgentJson = 8u,     ///< in the headless JSON's "config"
};

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

struct AgentSetting {
    std::string_view name{}; ///< the kept-settings note's name; the flag --NAME unless `flag`
    std::string_view flag{}; ///< the flag when it is not --NAME ("no-fallback"), else ""
    AgentSettingType type = AgentSettingType::Int;
    int& (*i)(AgentConfig&) = nullptr;                   ///< Int
    double& (*r)(AgentConfig&) = nullptr;                ///< Real
    bool& (*b)(AgentConfig&) = nullptr;                  ///< Bool
    std::optional<double>& (*o)(AgentConfig&) = nullptr; ///< Auto: the value as given
    double (*effective)(const AgentConfig&) = nullptr;   ///< Auto: the value in effect, which a
                                                         ///< save holds (nullptr: it holds `o`)
    int (*code)(const AgentConfig&) = nullptr;           ///< Choice: the code in effect
    void (*setCode)(AgentConfig&, int) = nullptr;        ///< Choice: store a code; -1 = auto
    std::string_view (*codeName)(int) = nullptr;         ///< Choice: a code's name
    std::string_view choices{};      ///< Choice: the flag's values, comma-separated, in help order
    int maxCode = 0;                 ///< Choice: the largest code a save may hold
    std::string_view defaultText{};  ///< Choice, Auto: the flag's default text
    double lo = 0, hi = 0;           ///< Int, Real, Auto: the range (kUnbounded: none)
    bool loOpen = false;             ///< Real: lo itself excluded
    double zeroOr = 0;               ///< Real: when > 0, 0 (off) or at least this
    std::string_view unit{};         ///< Real with zeroOr: after the least value in errors
    bool negated = false;            ///< Bool: the flag turns it off
    std::string_view help{};         ///< the flag's help
    std::string_view label{};        ///< in save errors ("mdp share")
    std::string_view infoRow{};      ///< `save info`'s row ("learning"), or "" (not shown)
    std::string_view info{};         ///< `save info`: "{}" is the value
    std::string_view infoSep = ", "; ///< before `info` when it is not first in its row
    std::string_view note{};         ///< Free: the note's name when it is not `name`
    std::string_view json{};         ///< key in the headless JSON's "config", or ""
    int flagSlot = 0;                ///< kAgentFlag: position among the learner flags
    int minor = 0;                   ///< save format minor that introduced it
    bool countsDepend = false;       ///< the learned counts depend on it
    WithSave withSave = WithSave::Kept;
    CrossRule cross = CrossRule::None; ///< a bound set by another setting (agentSettingMax)
    unsigned use = 0;
};

namespace settings_detail {
int stateCode(const AgentConfig& a);
void setState(AgentConfig& a, int code);
std::string_view stateName(int code);
int zoneRecordCode(const AgentConfig& a);
void setZoneRecord(AgentConfig& a, int code);
int egoRecordCode(const AgentConfig& a);
void setEgoRecord(AgentConfig& a, int code);
std::string_view ruleName(int code);
int sourceCode(const AgentConfig& a);
void setSource(AgentConfig& a, int code);
std::string_view sourceCodeName(int code);
int policyCode(const AgentConfig& a);
void setPolicy(AgentConfig& a, int code);
std::string_view policyCodeName(int code);
int rewardCode(const AgentConfig& a);
void setReward(AgentConfig& a, int code);
std::string_view rewardCodeName(int code);
double imitationInEffect(const AgentConfig& a);
} // namespace settings_detail

// A row's accessor of one AgentConfig member (a captureless lambda).
#define DODGE_AGENT_FIELD(type, member) [](AgentConfig& a) -> type& { return a.member; }

/** In save order (the order of a save's agent block, of the kept-settings note, of `save
 *  info`'s learner rows and of the JSON). A new saved row comes last. */
inline constexpr std::array kAgentSettings{
    AgentSetting{.name = "state",
                 .type = AgentSettingType::Choice,
                 .code = settings_detail::stateCode,
                 .setCode = settings_detail::setState,
                 .codeName = settings_detail::stateName,
                 .choices = "ego,paper",
                 .maxCode = 1,
                 .defaultText = "ego",
                 .help = "State encoder: ego (ours, default) or paper",
                 .label = "state kind",
                 .infoRow = "state",
                 .info = "{}",
                 .json = "state",
                 .countsDepend = true,
                 .withSave = WithSave::Shape,
                 .use = kAgentGameFlag | kAgentSave | kAgentJson},
    AgentSetting{.name = "zones",
                 .i = DODGE_AGENT_FIELD(int, zones),
                 .lo = 2,
                 .hi = 100,
                 .help = "Zones per side, G (paper state has 2*G^4 states)",
                 .label = "zones",
                 .infoRow = "state",
                 .info = "zones {}",
                 .json = "zones",
                 .flagSlot = 0,
                 .countsDepend = true,
                 .withSave = WithSave::Shape,
                 .cross = CrossRule::FitsArena,
                 .use = kAgentFlag | kAgentSave | kAgentJson},
    AgentSetting{.name = "ego-opponent",
                 .type = AgentSettingType::Bool,
                 .b = DODGE_AGENT_FIELD(bool, egoOpponent),
                 .help = "Add the opponent's direction and distance band to the ego state (14 "
                         "208 states)",
                 .label = "ego opponent",
                 .infoRow = "state",
                 .info = "ego opponent {}",
                 .flagSlot = 17,
                 .countsDepend = true,
                 .withSave = WithSave::Shape,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "record-rule",
                 .type = AgentSettingType::Choice,
                 .code = settings_detail::zoneRecordCode,
                 .setCode = settings_detail::setZoneRecord,
                 .codeName = settings_detail::ruleName,
                 .choices = "auto,change,tick,option",
                 .maxCode = 2, // option: ego state, format 1.2 on (persist/save_codec.cpp)
                 .defaultText = "auto",
                 .help = "When the zone level records a transition: change (state changed), "
                         "tick, option (ego only: the options its executor runs, a semi-MDP), or "
                         "auto (change for the paper state, option for ego)",
                 .label = "zone record rule",
                 .infoRow = "learning",
                 .info = "record {} (zone)",
                 .flagSlot = 10,
                 .countsDepend = true,
                 .cross = CrossRule::OptionNeedsEgo,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "ego-record-rule",
                 .type = AgentSettingType::Choice,
                 .code = settings_detail::egoRecordCode,
                 .setCode = settings_detail::setEgoRecord,
                 .codeName = settings_detail::ruleName,
                 .choices = "change,tick",
                 .maxCode = 1,
                 .defaultText = "tick",
                 .help = "Same for the egocentric level",
                 .label = "ego record rule",
                 .infoRow = "learning",
                 .info = "{} (ego)",
                 .infoSep = " / ",
                 .flagSlot = 11,
                 .countsDepend = true,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "observe",
                 .type = AgentSettingType::Choice,
                 .code = settings_detail::sourceCode,
                 .setCode = settings_detail::setSource,
                 .codeName = settings_detail::sourceCodeName,
                 .choices = "own,human,both",
                 .maxCode = 2,
                 .defaultText = "both",
                 .help = "Observation source: own (NPC's moves), human (role-swapped), both",
                 .label = "observation source",
                 .infoRow = "learning",
                 .info = "observe {}",
                 .flagSlot = 9,
                 .countsDepend = true,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "alpha",
                 .type = AgentSettingType::Auto,
                 .o = DODGE_AGENT_FIELD(std::optional<double>, alpha),
                 .defaultText = "auto",
                 .lo = 0,
                 .hi = kUnbounded,
                 .help = "Laplace prior per successor: a number >= 0, or auto = 1/|S|",
                 .label = "alpha",
                 .infoRow = "learning",
                 .info = "alpha {}",
                 .note = "prior (alpha)",
                 .flagSlot = 1,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "gamma",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, gamma),
                 .lo = 0,
                 .hi = 1,
                 .loOpen = true,
                 .help = "Discount factor in (0, 1]",
                 .label = "gamma",
                 .infoRow = "learning",
                 .info = "gamma {}",
                 .flagSlot = 2,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "epsilon",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, epsilon),
                 .lo = 1e-15,
                 .hi = 1,
                 .help = "Value iteration stops when the max change <= epsilon",
                 .label = "epsilon",
                 .infoRow = "learning",
                 .info = "epsilon {}",
                 .flagSlot = 3,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "imitation",
                 .type = AgentSettingType::Auto,
                 .o = DODGE_AGENT_FIELD(std::optional<double>, imitation),
                 .effective = settings_detail::imitationInEffect,
                 .defaultText = "auto",
                 .lo = 0,
                 .hi = 100,
                 .help = "beta, the weight of log pi_player: soft policy pi ~ pi_player^beta "
                         "exp(Q/tau); greedy: the reward term beta * log pi_player(a|s); auto = 1 "
                         "for soft, 0 for greedy (the paper); 0..100",
                 .label = "imitation",
                 .infoRow = "learning",
                 .info = "imitation {}",
                 .flagSlot = 4,
                 .minor = 1,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "half-life",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, halfLife),
                 .lo = 0,
                 .hi = 1e12,
                 .zeroOr = 1,
                 .unit = "tick",
                 .help = "Fade old observations, half-life in ticks (0 = off; else at least 1)",
                 .label = "half-life",
                 .infoRow = "learning",
                 .info = "half-life {}",
                 .flagSlot = 8,
                 .countsDepend = true,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "fallback",
                 .flag = "no-fallback",
                 .type = AgentSettingType::Bool,
                 .b = DODGE_AGENT_FIELD(bool, fallback),
                 .negated = true,
                 .help = "Never fall back to the FSM in barely-seen states (the paper's pure "
                         "conditions)",
                 .label = "fallback",
                 .infoRow = "play",
                 .info = "fallback {}",
                 .flagSlot = 12,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "confidence",
                 .i = DODGE_AGENT_FIELD(int, confidence),
                 .lo = 0,
                 .hi = 1'000'000,
                 .help = "Visits before a state's policy is trusted",
                 .label = "confidence",
                 .infoRow = "play",
                 .info = "confidence {}",
                 .flagSlot = 13,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "replan",
                 .i = DODGE_AGENT_FIELD(int, replan),
                 .lo = 1,
                 .hi = 100'000,
                 .help = "Ticks between zone goals (mdp-fsm; ego zone level)",
                 .label = "replan",
                 .infoRow = "play",
                 .info = "replan {}",
                 .flagSlot = 14,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "mdp-share",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, mdpShare),
                 .lo = 0,
                 .hi = 1,
                 .help = "hybrid: share of ticks the MDP steers",
                 .label = "mdp share",
                 .infoRow = "play",
                 .info = "mdp-share {}",
                 .flagSlot = 15,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "mistakes",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, mistakes),
                 .lo = 0,
                 .hi = 1,
                 .help = "Difficulty: share of the learned NPC's moves replaced by a late "
                         "reaction (last tick's move again) at a level score (doubled per point "
                         "it leads, halved per point behind)",
                 .label = "mistakes",
                 .infoRow = "play",
                 .info = "mistakes {}",
                 .flagSlot = 16,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "reward-hit",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, rewards.hit),
                 .lo = -1e6,
                 .hi = 1e6,
                 .help = "Penalty for being hit",
                 .label = "reward hit",
                 .infoRow = "rewards",
                 .info = "hit {}",
                 .flagSlot = 18,
                 .countsDepend = true,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "reward-near",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, rewards.near),
                 .lo = -1e6,
                 .hi = 1e6,
                 .help = "Penalty for a ball near",
                 .label = "reward near",
                 .infoRow = "rewards",
                 .info = "near {}",
                 .flagSlot = 19,
                 .countsDepend = true,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "reward-distance",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, rewards.distance),
                 .lo = -1e6,
                 .hi = 1e6,
                 .help = "Bonus for keeping the safe distance",
                 .label = "reward distance",
                 .infoRow = "rewards",
                 .info = "distance {}",
                 .flagSlot = 20,
                 .countsDepend = true,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "safe-cells",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, rewards.safeCells),
                 .lo = 0,
                 .hi = kUnbounded,
                 .loOpen = true,
                 .label = "safe cells",
                 .infoRow = "rewards",
                 .info = "safe cells {}",
                 .countsDepend = true,
                 .use = kAgentSave},
    AgentSetting{.name = "safe-zones",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, rewards.safeZones),
                 .lo = 0,
                 .hi = kUnbounded,
                 .loOpen = true,
                 .label = "safe zones",
                 .infoRow = "rewards",
                 .info = "safe zones {}",
                 .countsDepend = true,
                 .use = kAgentSave},
    AgentSetting{.name = "fsm threat window",
                 .i = DODGE_AGENT_FIELD(int, fsm.threatWindow),
                 .lo = 0,
                 .hi = INT32_MAX,
                 .label = "fsm threat window",
                 .infoRow = "fsm",
                 .info = "threat window {}",
                 .use = kAgentSave},
    AgentSetting{.name = "fsm near distance",
                 .i = DODGE_AGENT_FIELD(int, fsm.nearDistance),
                 .lo = 0,
                 .hi = INT32_MAX,
                 .label = "fsm near distance",
                 .infoRow = "fsm",
                 .info = "near {}",
                 .use = kAgentSave},
    AgentSetting{.name = "fsm far distance",
                 .i = DODGE_AGENT_FIELD(int, fsm.farDistance),
                 .lo = 0,
                 .hi = INT32_MAX,
                 .label = "fsm far distance",
                 .infoRow = "fsm",
                 .info = "far {}",
                 .use = kAgentSave},
    AgentSetting{.name = "fsm throw range",
                 .i = DODGE_AGENT_FIELD(int, fsm.throwRange),
                 .lo = 0,
                 .hi = INT32_MAX,
                 .label = "fsm throw range",
                 .infoRow = "fsm",
                 .info = "throw range {}",
                 .use = kAgentSave},
    AgentSetting{.name = "fsm mistake rate",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, fsm.mistakeRate),
                 .lo = 0,
                 .hi = 1,
                 .label = "fsm mistake rate",
                 .infoRow = "fsm",
                 .info = "mistake rate {}",
                 .use = kAgentSave},
    AgentSetting{.name = "fsm throw probability",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, fsm.throwProbability),
                 .lo = 0,
                 .hi = 1,
                 .label = "fsm throw probability",
                 .infoRow = "fsm",
                 .info = "throw probability {}",
                 .use = kAgentSave},
    AgentSetting{.name = "fsm wander persistence",
                 .i = DODGE_AGENT_FIELD(int, fsm.wanderPersistence),
                 .lo = 1,
                 .hi = INT32_MAX,
                 .label = "fsm wander persistence",
                 .infoRow = "fsm",
                 .info = "wander persistence {}",
                 .use = kAgentSave},
    AgentSetting{.name = "policy",
                 .type = AgentSettingType::Choice,
                 .code = settings_detail::policyCode,
                 .setCode = settings_detail::setPolicy,
                 .codeName = settings_detail::policyCodeName,
                 .choices = "auto,greedy,soft",
                 .maxCode = 1,
                 .defaultText = "auto",
                 .help = "How the learned levels act: greedy (argmax, the paper), soft (imitates "
                         "the player where it costs at most --value-loss), auto (greedy for "
                         "paper, soft for ego)",
                 .label = "policy kind",
                 .flagSlot = 5,
                 .minor = 2,
                 .withSave = WithSave::Silent, // the counts do not depend on it: could be Free
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "value-loss",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, valueLoss),
                 .lo = 0,
                 .hi = 1e6,
                 .help = "Soft policy: the most a decision may lose in expected Q, in reward units",
                 .label = "value loss",
                 .flagSlot = 6,
                 .minor = 2,
                 .withSave = WithSave::Silent, // the counts do not depend on it: could be Free
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "hold-ticks",
                 .i = DODGE_AGENT_FIELD(int, holdTicks),
                 .lo = 1,
                 .hi = kMaxHoldTicks,
                 .help = "Option zone level: ticks a hold (and a takeover segment) lasts at most",
                 .label = "hold ticks",
                 .flagSlot = 7,
                 .minor = 2,
                 .countsDepend = true,
                 // The option segments (and the duration bins) were recorded with it: the save's
                 // value is kept, and the kept note says so (Kept, the default).
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "reward-line",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, rewards.line),
                 .lo = -1e6,
                 .hi = 1e6,
                 .help = "Bonus per tick with a throwing chance (the option zone level's)",
                 .label = "reward line",
                 .infoRow = "engagement",
                 .info = "reward line {}",
                 .flagSlot = 21,
                 .minor = 4, // older saves recorded without it: read as 0 (save_codec.cpp)
                 .countsDepend = true,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "return-fire",
                 .flag = "no-return-fire",
                 .type = AgentSettingType::Bool,
                 .b = DODGE_AGENT_FIELD(bool, returnFire),
                 .negated = true,
                 .help = "Under threat, dodge at once instead of keeping a throwing chance while "
                         "standing is safe",
                 .label = "return fire",
                 .infoRow = "engagement",
                 .info = "return fire {}",
                 .flagSlot = 22,
                 .minor = 4,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "engage-after",
                 .i = DODGE_AGENT_FIELD(int, engageTicks),
                 .lo = 0,
                 .hi = 1000000,
                 .help = "Ticks without a throw by either side after which the NPC walks to a "
                         "throwing line (0 = never)",
                 .label = "engage after",
                 .infoRow = "engagement",
                 .info = "engage after {}",
                 .flagSlot = 23,
                 .minor = 4,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "calm-style",
                 .flag = "no-calm-style",
                 .type = AgentSettingType::Bool,
                 .b = DODGE_AGENT_FIELD(bool, calmStyle),
                 .negated = true,
                 .help = "The hold option patrols its zone instead of moving in the player's "
                         "calm style",
                 .label = "calm style",
                 .infoRow = "movement",
                 .info = "calm style {}",
                 .flagSlot = 24,
                 .minor = 5,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "persistence",
                 .flag = "no-persistence",
                 .type = AgentSettingType::Bool,
                 .b = DODGE_AGENT_FIELD(bool, persistence),
                 .negated = true,
                 .help = "The option level does not weigh its next option by the player's "
                         "persistence (keep the way, turn back, turn, hold)",
                 .label = "persistence",
                 .infoRow = "movement",
                 .info = "persistence {}",
                 .flagSlot = 25,
                 .minor = 5,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "symmetry-prior",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, symmetryPrior),
                 .lo = 0,
                 .hi = 1e6,
                 .help = "Ego level: pseudo-observations per (state, action) pooled from the "
                         "same situation turned by quarter turns (0 = none)",
                 .label = "symmetry prior",
                 .infoRow = "ego prior",
                 .info = "symmetry {}",
                 .flagSlot = 26,
                 .minor = 6, // older saves: the default (what they were solved with, unless a
                             // flag said otherwise: it was not saved then)
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "reward",
                 .type = AgentSettingType::Choice,
                 .code = settings_detail::rewardCode,
                 .setCode = settings_detail::setReward,
                 .codeName = settings_detail::rewardCodeName,
                 .choices = "fixed,learned",
                 .maxCode = 1,
                 .defaultText = "fixed",
                 .help = "The option zone level's reward (ego state; an experiment's paper "
                         "runs keep fixed): fixed (the --reward-* weights) or learned from the "
                         "player (inverse RL over reward features, docs/IRL.md)",
                 .label = "reward",
                 .infoRow = "reward",
                 .info = "{}",
                 .flagSlot = 27,
                 .minor = 6,
                 // The features are recorded only under a learned reward: the save's value is
                 // kept (with the note), so its counts and features stay consistent.
                 .countsDepend = true,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "reward-prior",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, rewardPrior),
                 .lo = 0,
                 .hi = 1e6,
                 .loOpen = true,
                 .help = "Learned reward: the prior's standard deviation around the hand-set "
                         "weights (small: little data changes little)",
                 .label = "reward prior",
                 .infoRow = "reward",
                 .info = "prior sd {}",
                 .flagSlot = 28,
                 .minor = 6,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "reward-temperature",
                 .type = AgentSettingType::Real,
                 .r = DODGE_AGENT_FIELD(double, rewardTemperature),
                 .lo = 0,
                 .hi = 1e6,
                 .loOpen = true,
                 .help = "Learned reward: the temperature of the player model it is fitted "
                         "under, in reward units (sets the weights' scale)",
                 .label = "reward temperature",
                 .infoRow = "reward",
                 .info = "temperature {}",
                 .flagSlot = 29,
                 .minor = 6,
                 .withSave = WithSave::Free,
                 .use = kAgentFlag | kAgentSave},
    AgentSetting{.name = "random-mistakes",
                 .type = AgentSettingType::Bool,
                 .b = DODGE_AGENT_FIELD(bool, randomMistakes),
                 .help = "Difficulty: a mistake is a random step instead of a late reaction (for "
                         "comparison; not saved)",
                 .flagSlot = 30,
                 .use = kAgentFlag},
    AgentSetting{.name = "chance-memory",
                 .i = DODGE_AGENT_FIELD(int, chanceMemory),
                 .lo = 0,
                 .hi = 100,
                 .help = "In a stand-off (no throw for twice engage-after), ticks a throwing "
                         "chance out of sight is remembered, so one that flickers ripens (0 = "
                         "forgotten at once; for comparison; not saved)",
                 .flagSlot = 31,
                 .use = kAgentFlag},
};

#undef DODGE_AGENT_FIELD

inline constexpr std::size_t kAgentSettingCount = kAgentSettings.size();

/** The row named `name` (exact), or nullptr. */
const AgentSetting* findAgentSetting(std::string_view name);
/** The row's index in kAgentSettings. */
std::size_t agentSettingIndex(const AgentSetting& s);
/** The learner flags (kAgentFlag) in help order (flagSlot). */
std::vector<std::size_t> agentFlagOrder();
/** The flag's name without dashes: `flag`, else `name`. */
std::string_view agentFlagName(const AgentSetting& s);

/** Is `v` within the row's range (lo, hi, loOpen, zeroOr)? */
bool agentSettingInRange(const AgentSetting& s, double v);
/** The largest value (Int) or code (Choice) row `s` may hold given the arena `g` and the
 *  rows before it in `a` (a save reads them in row order): the row's top (hi, maxCode), lowered
 *  by its CrossRule (zones: min(W, H); the option record rule: the ego state only). */
int agentSettingMax(const AgentSetting& s, const AgentConfig& a, const core::GameConfig& g);
/** The flags' error when `a` holds more than agentSettingMax for row `s` ("--zones: 9 zones per
 *  side do not fit a 12x8 arena (at most 8)"), else "". */
std::string crossRuleError(const AgentSetting& s, const AgentConfig& a, const core::GameConfig& g);
/** What a number must be, for errors: "a number in 0..100", "a number >= 0". */
std::string agentSettingExpects(const AgentSetting& s);
/** The value in effect as a number: Int, Real, Bool 0/1, Choice code, Auto in effect; nullopt
 *  for an Auto row whose save holds `auto`. */
std::optional<double> agentSettingValue(const AgentSetting& s, const AgentConfig& c);
/** Do `a` and `b` hold the same value in effect for the row? */
bool sameAgentSetting(const AgentSetting& s, const AgentConfig& a, const AgentConfig& b);
/** Copy the row's value as given (an Auto or Choice row's `auto` stays auto) from one config to
 *  another. */
void copyAgentSetting(const AgentSetting& s, const AgentConfig& from, AgentConfig& to);
/** The value as `save info` and the kept-settings note write it: "0.95", "on", "change",
 *  "auto". */
std::string agentSettingText(const AgentSetting& s, const AgentConfig& c);
/** A Choice or Auto row's flag text ("auto", "greedy", "0.5") into `c`; false if it is not
 *  one of the row's values (Auto: a number in range, or `auto`). */
bool parseAgentSetting(const AgentSetting& s, std::string_view text, AgentConfig& c);
/** `save info`'s learner rows: (row name, text) in save order, e.g. ("play", "fallback on,
 *  confidence 3, ..."). */
std::vector<std::pair<std::string_view, std::string>> describeAgentSettings(const AgentConfig& c);

} // namespace dodge::agent
