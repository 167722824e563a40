/** @file The learner settings' table (agent/agent_settings.hpp): each row's flag, save field,
 *  equality, kept-settings note and `save info` text come from the row, with the row's range. */
#include "../persist/persist_support.hpp"
#include "dodge/agent/agent_settings.hpp"
#include "dodge/app/options.hpp"
#include "dodge/persist/save_store.hpp"
#include "support/game_flags.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <optional>
#include <set>
#include <string>
#include <vector>

using namespace dodge;
using agent::AgentSetting;
using agent::AgentSettingType;
using agent::kAgentSettings;

namespace {

const auto parseGame = test::parseGameFlags; // the CLI11 or finalize error, if any

/** A value of the row other than the one `c` holds, within the row's range. */
void changeSetting(const AgentSetting& s, agent::AgentConfig& c) {
    switch (s.type) {
    case AgentSettingType::Int:
        s.i(c) =
            s.i(c) == static_cast<int>(s.lo) ? static_cast<int>(s.lo) + 1 : static_cast<int>(s.lo);
        break;
    case AgentSettingType::Real: {
        const double top = std::min(s.hi, std::max(s.lo, 0.0) + 2.0);
        const double mid = (std::max(s.lo, s.zeroOr) + top) / 2;
        s.r(c) = s.r(c) == mid ? top : mid;
        break;
    }
    case AgentSettingType::Bool:
        s.b(c) = !s.b(c);
        break;
    case AgentSettingType::Auto:
        s.o(c) = agent::agentSettingValue(s, c) == std::optional<double>(0.5)
                     ? std::optional<double>(0.75)
                     : std::optional<double>(0.5);
        break;
    case AgentSettingType::Choice:
        s.setCode(c, (s.code(c) + 1) % (s.maxCode + 1));
        break;
    }
}

/** A small trained paper NPC's save (32 states), as the save tests make it. */
persist::SaveData smallSaveData() {
    core::GameConfig game = test::smallGame();
    agent::AgentConfig config;
    config.state = agent::StateKind::Paper;
    config.zones = 2;
    auto npc = test::trainNpc(game, config, 300);
    return test::snapshotOf(*npc, game);
}

} // namespace

TEST_CASE("agent settings: every row is complete, and names, flags and labels are unique") {
    std::set<std::string_view> names;
    std::set<std::string_view> labels;
    std::set<int> slots;
    for (const AgentSetting& s : kAgentSettings) {
        CAPTURE(s.name);
        CHECK(names.insert(s.name).second);
        if ((s.use & agent::kAgentSave) != 0) {
            CHECK(labels.insert(s.label).second);
            CHECK(s.minor <= persist::kFormatMinor);
        }
        if ((s.use & (agent::kAgentFlag | agent::kAgentGameFlag)) != 0) {
            CHECK_FALSE(s.help.empty());
        }
        if ((s.use & agent::kAgentFlag) != 0) {
            CHECK(slots.insert(s.flagSlot).second);
        }
        if (s.type == AgentSettingType::Choice) {
            for (int code = 0; code <= s.maxCode; ++code) {
                agent::AgentConfig c;
                REQUIRE(agent::parseAgentSetting(s, s.codeName(code), c));
                CHECK(s.code(c) == code);
            }
            agent::AgentConfig c;
            CHECK_FALSE(agent::parseAgentSetting(s, "no-such-value", c));
        }
    }
    CHECK(agent::agentFlagOrder().size() == slots.size());
}

TEST_CASE("agent settings: a value the flag refuses is refused in a save too, and one it takes "
          "is read back") {
    const persist::SaveData base = smallSaveData();
    for (const AgentSetting& s : kAgentSettings) {
        if ((s.use & agent::kAgentSave) == 0 ||
            (s.type != AgentSettingType::Int && s.type != AgentSettingType::Real)) {
            continue;
        }
        CAPTURE(s.name);
        // Just outside the range: below lo (or lo itself when open), above hi when it is finite.
        std::vector<double> bad{s.loOpen ? s.lo : s.lo - 1};
        if (s.hi != agent::kUnbounded && s.hi < 2e9) {
            bad.push_back(s.type == AgentSettingType::Int ? s.hi + 1 : s.hi * 2 + 1);
        }
        if (s.zeroOr > 0) {
            bad.push_back(s.zeroOr / 2);
        }
        for (const double v : bad) {
            CAPTURE(v);
            if ((s.use & agent::kAgentFlag) != 0) {
                app::GameOptions o;
                const std::string text = s.type == AgentSettingType::Int
                                             ? std::to_string(static_cast<long long>(v))
                                             : persist::formatNumber(v);
                CHECK(parseGame({"--" + std::string(agent::agentFlagName(s)), text}, o));
            }
            persist::SaveData d = base;
            if (s.type == AgentSettingType::Int) {
                s.i(d.agent) = static_cast<int>(v);
            } else {
                s.r(d.agent) = v;
            }
            const persist::DecodeResult r = persist::decodeFile(persist::encodeFile(d));
            REQUIRE_FALSE(r.ok());
            CHECK(r.problem.find(std::string(s.label) + ": ") != std::string::npos);
        }
        if (s.withSave == agent::WithSave::Shape) {
            continue; // another value is another state space
        }
        // Inside the range, both ends: read back as written.
        for (const double v : {s.loOpen ? std::nextafter(s.lo, s.hi) : s.lo,
                               s.hi == agent::kUnbounded ? s.lo + 1e9 : s.hi}) {
            CAPTURE(v);
            persist::SaveData d = base;
            if (s.type == AgentSettingType::Int) {
                s.i(d.agent) = static_cast<int>(v);
            } else {
                s.r(d.agent) = v;
            }
            const persist::DecodeResult r = persist::decodeFile(persist::encodeFile(d));
            REQUIRE(r.ok());
            CHECK(agent::agentSettingValue(s, r.data->agent) ==
                  agent::agentSettingValue(s, d.agent));
        }
    }
}

TEST_CASE("agent settings: each saved row takes part in equality, the save and the kept note") {
    const persist::SaveData base = smallSaveData();
    agent::AgentConfig all = base.agent; // every non-shape row changed, then saved and read back
    for (const AgentSetting& s : kAgentSettings) {
        if ((s.use & agent::kAgentSave) == 0) {
            continue;
        }
        CAPTURE(s.name);
        agent::AgentConfig changed = base.agent;
        changeSetting(s, changed);
        CHECK_FALSE(agent::sameAgentSetting(s, base.agent, changed));
        CHECK_FALSE(persist::sameAgentConfig(base.agent, changed));
        const auto kept = persist::keptSettings(base.agent, changed);
        // The row's own entry (another may follow from it: the state changes the zone record
        // rule in effect, the policy the imitation weight in effect).
        const std::string entry = std::string(s.name) + " " +
                                  agent::agentSettingText(s, base.agent) + " (asked " +
                                  agent::agentSettingText(s, changed) + ")";
        const bool noted = std::find(kept.begin(), kept.end(), entry) != kept.end();
        CHECK(noted ==
              (s.withSave == agent::WithSave::Kept || s.withSave == agent::WithSave::Free));
        if (s.withSave == agent::WithSave::Kept || s.withSave == agent::WithSave::Free) {
            CHECK(kept.size() == 1);
        }
        const bool optionRule =
            s.name == "record-rule" && changed.zoneRecordRule() == agent::RecordRule::Option;
        if (s.withSave != agent::WithSave::Shape && !optionRule) {
            changeSetting(s, all); // (the option rule is the ego state's only)
        }
    }
    persist::SaveData d = base;
    d.agent = all;
    const persist::DecodeResult r = persist::decodeFile(persist::encodeFile(d));
    REQUIRE(r.ok());
    CHECK(persist::sameAgentConfig(r.data->agent, all));
    CHECK_FALSE(persist::sameAgentConfig(r.data->agent, base.agent));
}

TEST_CASE("agent settings: save info's learner rows come from the rows, in save order") {
    const auto rows = agent::describeAgentSettings(agent::AgentConfig{});
    std::vector<std::string_view> names;
    for (const auto& [name, text] : rows) {
        names.push_back(name);
    }
    CHECK(names == std::vector<std::string_view>{"state",
                                                 "learning",
                                                 "play",
                                                 "rewards",
                                                 "fsm",
                                                 "engagement",
                                                 "movement",
                                                 "ego prior",
                                                 "reward"});
    // The defaults, as `save info` writes them.
    CHECK(rows[0].second == "ego, zones 5, ego opponent off");
    CHECK(rows[1].second == "record option (zone) / tick (ego), observe both, alpha auto, gamma "
                            "0.95, epsilon 1e-06, imitation 1, half-life 0");
    CHECK(rows[2].second == "fallback on, confidence 3, replan 20, mdp-share 0.9, mistakes 0.085");
    CHECK(rows[5].second == "reward line 1, return fire on, engage after 60");
    CHECK(rows[6].second == "calm style on, persistence on");
}

TEST_CASE("agent settings: a free setting given with a save replaces the save's, auto is a value") {
    app::GameOptions o;
    REQUIRE_FALSE(parseGame({"--gamma", "0.5", "--imitation", "auto", "--no-fallback"}, o));
    const AgentSetting* gamma = agent::findAgentSetting("gamma");
    const AgentSetting* imitation = agent::findAgentSetting("imitation");
    const AgentSetting* fallback = agent::findAgentSetting("fallback");
    REQUIRE(gamma != nullptr);
    REQUIRE(imitation != nullptr);
    REQUIRE(fallback != nullptr);
    CHECK(o.agentGiven[agent::agentSettingIndex(*gamma)]);
    CHECK(o.agentGiven[agent::agentSettingIndex(*imitation)]);
    CHECK_FALSE(o.agentGiven[agent::agentSettingIndex(*agent::findAgentSetting("mistakes"))]);
    CHECK(o.agent.gamma == 0.5);
    CHECK_FALSE(o.agent.imitation.has_value());
    CHECK_FALSE(o.agent.fallback);
}

// The bounds one setting puts on another (zones fit the arena; the option record rule is the
// ego state's only) were written twice, in app::finalize and in the save reader (which matched
// the rows by name). Both now ask agent::agentSettingMax: each refuses exactly past it.
TEST_CASE("agent settings: the flags and the save reader refuse exactly past agentSettingMax") {
    const persist::SaveData base = smallSaveData(); // a 12x8 arena
    const std::string arena =
        std::to_string(base.game.width) + "x" + std::to_string(base.game.height);
    int rules = 0;
    for (const AgentSetting& s : kAgentSettings) {
        if (s.cross == agent::CrossRule::None) {
            continue;
        }
        ++rules;
        for (const agent::StateKind state : {agent::StateKind::Paper, agent::StateKind::Ego}) {
            agent::AgentConfig a = base.agent;
            a.state = state;
            const int most = agent::agentSettingMax(s, a, base.game);
            const bool choice = s.type == AgentSettingType::Choice;
            CAPTURE(s.name);
            CAPTURE(agent::stateKindName(state));
            CAPTURE(most);
            const bool ego = state == agent::StateKind::Ego;
            CHECK(most == (choice ? (ego ? s.maxCode : s.maxCode - 1)
                                  : std::min(base.game.width, base.game.height)));
            const auto text = [&](int v) {
                return choice ? std::string(s.codeName(v)) : std::to_string(v);
            };
            const auto flags = [&](int v) {
                app::GameOptions o;
                return parseGame({"--arena",
                                  arena,
                                  "--state",
                                  std::string(agent::stateKindName(state)),
                                  "--" + std::string(agent::agentFlagName(s)),
                                  text(v)},
                                 o);
            };
            CHECK_FALSE(flags(most));
            if (!choice || most < s.maxCode) {
                const std::optional<std::string> refused = flags(most + 1);
                REQUIRE(refused);
                agent::AgentConfig over = a;
                if (choice) {
                    s.setCode(over, most + 1);
                } else {
                    s.i(over) = most + 1;
                }
                CHECK(*refused == agent::crossRuleError(s, over, base.game));
                persist::SaveData d = base;
                d.agent = over;
                const persist::DecodeResult r = persist::decodeFile(persist::encodeFile(d));
                REQUIRE_FALSE(r.ok());
                CHECK(r.problem.find(std::string(s.label) + ": ") != std::string::npos);
            }
        }
    }
    CHECK(rules == 2);
}
