// Shared command-line flags for the game rules and the learning NPC.
#include "dodge/app/options.hpp"

#include "dodge/agent/mdp_level.hpp"
#include "dodge/app/budget.hpp"
#include "dodge/core/limits.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace dodge::app {

/** Reject NaN and infinities, which CLI::Range lets through (NaN compares false both ways). */
const CLI::Validator kFinite(
    [](std::string& text) -> std::string {
        double v = 0;
        const char* e = text.data() + text.size();
        const auto r = std::from_chars(text.data(), e, v);
        if (r.ec != std::errc{} || r.ptr != e || !std::isfinite(v)) {
            return "expected a finite number, got '" + text + "'";
        }
        return {};
    },
    "FINITE");

/** A seed is 0 .. 2^64-1 in plain digits: CLI11 alone wraps "-1" and saturates overflow. */
const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* e = text.data() + text.size();
        const auto r = std::from_chars(text.data(), e, v);
        if (text.empty() || text[0] < '0' || text[0] > '9' || r.ec != std::errc{} || r.ptr != e) {
            return "expected an integer 0..18446744073709551615, got '" + text + "'";
        }
        return {};
    },
    "SEED");

namespace {
void addRunSettingFlags(CLI::App& app, GameOptions& o, unsigned place);
} // namespace

void addGameFlags(CLI::App& app, GameOptions& o) {
    for (std::size_t i = 0; i < core::kGameSettingCount; ++i) {
        const core::GameSetting& s = core::kGameSettings[i];
        if ((s.use & core::kUseFlag) == 0) {
            continue;
        }
        const std::string flag = "--" + std::string(s.name);
        CLI::Option* opt = nullptr;
        switch (s.type) {
        case core::SettingType::Size:
            // Parsed and checked by finalize() (the text holds both sides).
            opt = app.add_option(
                flag,
                o.arena,
                fmt::format("{} ({}..{} x {}..{})", s.help, s.lo, s.hi, s.lo2, s.hi2));
            break;
        case core::SettingType::Seed:
            opt = app.add_option(flag, o.game.*s.seed, std::string(s.help))->check(kSeed);
            break;
        case core::SettingType::Int:
            opt = app.add_option(flag, o.game.*s.member, std::string(s.help))
                      ->check(CLI::Range(s.lo, s.hi));
            break;
        }
        o.gameFlags[i] = opt->capture_default_str();
    }
    addRunSettingFlags(app, o, kRunRulesFlag); // --tps
}

namespace {

std::vector<std::string> splitChoices(std::string_view list) {
    std::vector<std::string> out;
    while (!list.empty()) {
        const std::size_t comma = list.find(',');
        out.emplace_back(list.substr(0, comma));
        list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
    }
    return out;
}

/** kFinite, then the row's range: CLI::Range, or a message that shows an open or missing end. */
CLI::Option* checkRowRange(CLI::Option* opt, const agent::AgentSetting& s) {
    opt->check(kFinite);
    if (s.loOpen) {
        // Not CLI::Range, whose message ("not in range 0.000000 to 1.000000") hides the open
        // end. kFinite ran first: a finite number.
        opt->check(CLI::Validator(
            [&s](std::string& text) -> std::string {
                return agent::agentSettingInRange(s, std::stod(text))
                           ? std::string()
                           : fmt::format("expected a number in ({}, {}] ({} excluded), got '{}'",
                                         s.lo,
                                         s.hi,
                                         s.lo,
                                         text);
            },
            fmt::format("({}, {}]", s.lo, s.hi)));
    } else if (s.hi == agent::kUnbounded) {
        opt->check(CLI::Validator(
            [&s](std::string& text) -> std::string {
                return agent::agentSettingInRange(s, std::stod(text))
                           ? std::string()
                           : fmt::format(
                                 "expected {}, got '{}'", agent::agentSettingExpects(s), text);
            },
            agent::agentSettingExpects(s)));
    } else {
        opt->check(CLI::Range(s.lo, s.hi)); // zeroOr: finalize()
    }
    return opt;
}

/** Register row `i` of agent::kAgentSettings as its type asks (the range is the row's). */
void addAgentSettingFlag(CLI::App& app, GameOptions& o, std::size_t i) {
    using agent::AgentSettingType;
    const agent::AgentSetting& s = agent::kAgentSettings[i];
    const std::string flag = "--" + std::string(agent::agentFlagName(s));
    const std::string help(s.help);
    CLI::Option* opt = nullptr;
    switch (s.type) {
    case AgentSettingType::Int:
        opt = app.add_option(flag, s.i(o.agent), help)
                  ->check(CLI::Range(static_cast<int>(s.lo), static_cast<int>(s.hi)))
                  ->capture_default_str();
        break;
    case AgentSettingType::Real:
        opt = checkRowRange(app.add_option(flag, s.r(o.agent), help), s);
        opt->capture_default_str();
        break;
    case AgentSettingType::Bool:
        // A negated flag has no variable: finalize() turns the setting off when it was given.
        opt = s.negated ? app.add_flag(flag, help) : app.add_flag(flag, s.b(o.agent), help);
        break;
    case AgentSettingType::Auto:
        opt = app.add_option(flag, o.agentText[i], help)->capture_default_str(); // finalize()
        break;
    case AgentSettingType::Choice:
        opt = app.add_option(flag, o.agentText[i], help)
                  ->check(CLI::IsMember(splitChoices(s.choices)))
                  ->capture_default_str();
        break;
    }
    o.agentFlags[i] = opt;
}

/** A Ticks run setting's flag `--NAME` into `ticks`, in the row's range. */
CLI::Option*
addTicksFlag(CLI::App& app, const RunSetting& s, std::int64_t& ticks, const std::string& help) {
    return app.add_option("--" + std::string(s.name), ticks, help)
        ->check(CLI::Range(s.lo, s.hi))
        ->capture_default_str();
}

/** Register run setting `s` (kRunSettings): a Choice as the flag's text, the others in their
 *  ranges. */
CLI::Option* addRunSettingFlag(CLI::App& app, const RunSetting& s, GameOptions& o) {
    const std::string flag = "--" + std::string(s.name);
    const std::string help(s.help);
    switch (s.type) {
    case RunSettingType::Choice:
        return app.add_option(flag, o.*s.text, help)
            ->check(CLI::IsMember(splitChoices(s.choices)))
            ->capture_default_str(); // finalize()
    case RunSettingType::Ticks:
        return addTicksFlag(app, s, o.*s.ticks, help);
    case RunSettingType::Real:
        return app.add_option(flag, o.*s.real, help)
            ->check(kFinite)
            ->check(CLI::Range(s.realLo, s.realHi))
            ->capture_default_str();
    case RunSettingType::Tps:
        return app.add_option(flag, o.*s.real, help)
            ->check(CLI::Validator(
                [](std::string& text) -> std::string {
                    double tps = 0;
                    return core::parseTps(text, tps)
                               ? std::string()
                               : "expected " + core::tpsExpects() + ", got '" + text + "'";
                },
                core::tpsExpects()))
            ->capture_default_str();
    case RunSettingType::Bool:
        break;
    }
    throw std::logic_error("addRunSettingFlag: row '" + std::string(s.name) + "' has no flag");
}

/** Register the game flags of the rows whose use holds `place`, in row order. */
void addRunSettingFlags(CLI::App& app, GameOptions& o, unsigned place) {
    for (const RunSetting& s : kRunSettings) {
        if ((s.use & place) != 0) {
            CLI::Option* opt = addRunSettingFlag(app, s, o);
            if (s.given != nullptr) {
                o.*s.given = opt;
            }
        }
    }
}

/** Digits as std::from_chars reads them, the whole text. */
template <class T>
bool parseNumber(std::string_view text, T& v) {
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

} // namespace

RunOptions::RunOptions() {
    for (const RunSetting& s : kRunSettings) {
        switch (s.type) {
        case RunSettingType::Choice:
            if (!s.parse(s.defaultText, *this)) {
                throw std::logic_error("run setting '" + std::string(s.name) +
                                       "': its default is not one of its choices");
            }
            break;
        case RunSettingType::Ticks:
            if (s.ticks != nullptr) {
                this->*s.ticks = static_cast<std::int64_t>(s.def);
            }
            break;
        case RunSettingType::Real:
        case RunSettingType::Tps:
            this->*s.real = s.def;
            break;
        case RunSettingType::Bool:
            this->*s.flag = s.def != 0;
            break;
        }
    }
}

GameOptions::GameOptions() {
    for (const RunSetting& s : kRunSettings) {
        if (s.type == RunSettingType::Choice) {
            this->*s.text = std::string(s.defaultText);
        }
    }
}

bool runSettingFromText(const RunSetting& s, std::string_view text, RunOptions& o) {
    switch (s.type) {
    case RunSettingType::Choice:
        return s.parse(text, o);
    case RunSettingType::Ticks: {
        std::int64_t v = 0;
        if (s.ticks == nullptr || !parseNumber(text, v) || v < s.lo || v > s.hi) {
            return false;
        }
        o.*s.ticks = v;
        return true;
    }
    case RunSettingType::Real: {
        double v = 0;
        if (!parseNumber(text, v) || !std::isfinite(v) || v < s.realLo || v > s.realHi) {
            return false;
        }
        o.*s.real = v;
        return true;
    }
    case RunSettingType::Tps:
        return core::parseTps(text, o.*s.real); // realLo..realHi
    case RunSettingType::Bool: {
        std::int64_t v = 0;
        if (!parseNumber(text, v) || (v != 0 && v != 1)) {
            return false;
        }
        o.*s.flag = v == 1;
        return true;
    }
    }
    return false;
}

std::string runSettingText(const RunSetting& s, const RunOptions& o) {
    switch (s.type) {
    case RunSettingType::Choice:
        return std::string(s.valueName(o));
    case RunSettingType::Ticks:
        return s.ticks != nullptr ? fmt::format("{}", o.*s.ticks) : std::string();
    case RunSettingType::Real:
    case RunSettingType::Tps:
        return fmt::format("{}", o.*s.real);
    case RunSettingType::Bool:
        return o.*s.flag ? "1" : "0";
    }
    return {};
}

std::int64_t experimentRunDefault(std::string_view name) {
    const RunSetting* s = findRunSetting(name);
    if (s == nullptr || (s->use & kRunExperimentFlag) == 0) {
        throw std::logic_error("experimentRunDefault: no experiment row '" + std::string(name) +
                               "'");
    }
    return s->experimentDef;
}

CLI::Option* addExperimentRunFlag(CLI::App& app, std::string_view name, std::int64_t& ticks) {
    const RunSetting* s = findRunSetting(name);
    if (s == nullptr || s->type != RunSettingType::Ticks || (s->use & kRunExperimentFlag) == 0) {
        throw std::logic_error("addExperimentRunFlag: no experiment row '" + std::string(name) +
                               "'");
    }
    return addTicksFlag(app, *s, ticks, std::string(s->experimentHelp));
}

std::array<std::string, agent::kAgentSettingCount> GameOptions::agentDefaultTexts() {
    std::array<std::string, agent::kAgentSettingCount> texts;
    for (std::size_t i = 0; i < agent::kAgentSettingCount; ++i) {
        texts[i] = agent::kAgentSettings[i].defaultText;
    }
    return texts;
}

void addLearnerFlags(CLI::App& app, GameOptions& o) {
    for (const std::size_t i : agent::agentFlagOrder()) {
        addAgentSettingFlag(app, o, i);
    }
}

void addAgentFlags(CLI::App& app, GameOptions& o) {
    for (std::size_t i = 0; i < agent::kAgentSettingCount; ++i) {
        if ((agent::kAgentSettings[i].use & agent::kAgentGameFlag) != 0) {
            addAgentSettingFlag(app, o, i); // --state
        }
    }
    addRunSettingFlags(app, o, kRunNpcFlag); // --mode, --train-ticks
    addLearnerFlags(app, o);
    addRunSettingFlags(app, o, kRunOnlineFlag); // --kl-threshold, --min-solve-interval
}

core::Status finalize(GameOptions& o) {
    const auto given = [](const CLI::Option* opt) { return opt != nullptr && opt->count() > 0; };
    for (const core::GameSetting& s : core::kGameSettings) {
        if (s.type == core::SettingType::Size && (s.use & core::kUseFlag) != 0 &&
            !core::parseSetting(s, o.arena, o.game)) {
            return core::Status::fail(fmt::format(
                "--{}: expected {}, got '{}'", s.name, core::settingExpects(s), o.arena));
        }
    }
    for (const RunSetting& s : kRunSettings) {
        if (s.type == RunSettingType::Choice && !s.parse(o.*s.text, o)) {
            return core::Status::fail(
                fmt::format("--{}: expected one of {}, got '{}'", s.name, s.choices, o.*s.text));
        }
    }
    for (std::size_t i = 0; i < agent::kAgentSettingCount; ++i) {
        using agent::AgentSettingType;
        const agent::AgentSetting& s = agent::kAgentSettings[i];
        o.agentGiven[i] = given(o.agentFlags[i]);
        const std::string_view flag = agent::agentFlagName(s);
        switch (s.type) {
        case AgentSettingType::Choice:
            if (!agent::parseAgentSetting(s, o.agentText[i], o.agent)) {
                return core::Status::fail(fmt::format(
                    "--{}: expected one of {}, got '{}'", flag, s.choices, o.agentText[i]));
            }
            break;
        case AgentSettingType::Auto:
            if (!agent::parseAgentSetting(s, o.agentText[i], o.agent)) {
                return core::Status::fail(fmt::format("--{}: expected {} or 'auto', got '{}'",
                                                      flag,
                                                      agent::agentSettingExpects(s),
                                                      o.agentText[i]));
            }
            break;
        case AgentSettingType::Bool:
            if (s.negated && o.agentGiven[i]) {
                s.b(o.agent) = false;
            }
            break;
        case AgentSettingType::Real:
            if (s.zeroOr > 0 && !agent::agentSettingInRange(s, s.r(o.agent))) {
                return core::Status::fail(
                    fmt::format("--{}: expected 0 (off) or at least {} {}, got {}",
                                flag,
                                s.zeroOr,
                                s.unit,
                                s.r(o.agent)));
            }
            break;
        case AgentSettingType::Int:
            break;
        }
    }
    // The bounds one setting puts on another (zones fit the arena, the option rule is ego only):
    // agent::agentSettingMax, which the save reader checks too.
    for (const agent::AgentSetting& s : agent::kAgentSettings) {
        if (std::string e = agent::crossRuleError(s, o.agent, o.game); !e.empty()) {
            return core::Status::fail(std::move(e));
        }
    }
    if (o.agent.learnedReward && !o.agent.zoneOptions()) {
        return core::Status::fail(std::string(
            "--reward learned: only the option zone level learns a reward (the ego state with "
            "the default --record-rule)"));
    }
    // Estimated before anything is allocated: --zones 100 would be 2e8 states.
    if (core::Status over = checkLearnerBudget(o.agent); !over) {
        return over;
    }
    return {};
}

CLI::Option* checkAgentRange(CLI::Option* opt, std::string_view name) {
    const agent::AgentSetting* s = agent::findAgentSetting(name);
    if (s == nullptr ||
        (s->type != agent::AgentSettingType::Real && s->type != agent::AgentSettingType::Auto) ||
        s->zeroOr > 0) {
        throw std::logic_error("checkAgentRange: no number row '" + std::string(name) + "'");
    }
    return checkRowRange(opt, *s);
}

} // namespace dodge::app
