// The learner settings' table (agent/agent_settings.hpp): lookup, values, text and ranges.
#include "dodge/agent/agent_settings.hpp"

#include "dodge/agent/zones.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace dodge::agent {

namespace settings_detail {

int stateCode(const AgentConfig& a) {
    return a.state == StateKind::Paper ? 0 : 1;
}
void setState(AgentConfig& a, int code) {
    a.state = code == 0 ? StateKind::Paper : StateKind::Ego;
}
std::string_view stateName(int code) {
    return stateKindName(code == 0 ? StateKind::Paper : StateKind::Ego);
}
namespace {
int ruleCode(RecordRule r) {
    return r == RecordRule::Tick ? 0 : (r == RecordRule::Change ? 1 : 2);
}
RecordRule ruleOf(int code) {
    return code == 0 ? RecordRule::Tick : (code == 1 ? RecordRule::Change : RecordRule::Option);
}
} // namespace
int zoneRecordCode(const AgentConfig& a) {
    return ruleCode(a.zoneRecordRule()); // saves hold the rule in effect, never 'auto'
}
void setZoneRecord(AgentConfig& a, int code) {
    a.zoneRecord = code < 0 ? std::nullopt : std::optional<RecordRule>(ruleOf(code));
}
int egoRecordCode(const AgentConfig& a) {
    return ruleCode(a.egoRecord);
}
void setEgoRecord(AgentConfig& a, int code) {
    a.egoRecord = ruleOf(code);
}
std::string_view ruleName(int code) {
    return recordRuleName(ruleOf(code));
}
int sourceCode(const AgentConfig& a) {
    return a.source == Source::Own ? 0 : (a.source == Source::Human ? 1 : 2);
}
void setSource(AgentConfig& a, int code) {
    a.source = code == 0 ? Source::Own : (code == 1 ? Source::Human : Source::Both);
}
std::string_view sourceCodeName(int code) {
    return sourceName(code == 0 ? Source::Own : (code == 1 ? Source::Human : Source::Both));
}
int policyCode(const AgentConfig& a) {
    return a.policyKind() == PolicyKind::Greedy ? 0 : 1;
}
void setPolicy(AgentConfig& a, int code) {
    a.policy = code < 0
                   ? std::nullopt
                   : std::optional<PolicyKind>(code == 0 ? PolicyKind::Greedy : PolicyKind::Soft);
}
std::string_view policyCodeName(int code) {
    return policyKindName(code == 0 ? PolicyKind::Greedy : PolicyKind::Soft);
}
int rewardCode(const AgentConfig& a) {
    return a.learnedReward ? 1 : 0;
}
void setReward(AgentConfig& a, int code) {
    a.learnedReward = code == 1;
}
std::string_view rewardCodeName(int code) {
    return code == 1 ? "learned" : "fixed";
}
double imitationInEffect(const AgentConfig& a) {
    return a.imitationWeight();
}

} // namespace settings_detail

namespace {

/** The rows read a config through their non-const accessors; reading does not change it. */
AgentConfig& readable(const AgentConfig& c) {
    return const_cast<AgentConfig&>(c);
}

std::string shortest(double v) {
    std::array<char, 32> buf{};
    const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return {buf.data(), res.ptr};
}

} // namespace

const AgentSetting* findAgentSetting(std::string_view name) {
    for (const AgentSetting& s : kAgentSettings) {
        if (s.name == name) {
            return &s;
        }
    }
    return nullptr;
}

std::size_t agentSettingIndex(const AgentSetting& s) {
    return static_cast<std::size_t>(&s - kAgentSettings.data());
}

std::vector<std::size_t> agentFlagOrder() {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < kAgentSettingCount; ++i) {
        if ((kAgentSettings[i].use & kAgentFlag) != 0) {
            order.push_back(i);
        }
    }
    std::stable_sort(order.begin(), order.end(), [](std::size_t x, std::size_t y) {
        return kAgentSettings[x].flagSlot < kAgentSettings[y].flagSlot;
    });
    return order;
}

std::string_view agentFlagName(const AgentSetting& s) {
    return s.flag.empty() ? s.name : s.flag;
}

bool agentSettingInRange(const AgentSetting& s, double v) {
    if (s.zeroOr > 0 && v != 0.0 && v < s.zeroOr) {
        return false;
    }
    return (s.loOpen ? v > s.lo : v >= s.lo) && v <= s.hi;
}

int agentSettingMax(const AgentSetting& s, const AgentConfig& a, const core::GameConfig& g) {
    const int top = s.type == AgentSettingType::Choice ? s.maxCode : static_cast<int>(s.hi);
    switch (s.cross) {
    case CrossRule::None:
        break;
    case CrossRule::FitsArena:
        return std::min(top, ZoneGrid::maxZones(g.width, g.height));
    case CrossRule::OptionNeedsEgo:
        return a.state == StateKind::Ego ? top : top - 1;
    }
    return top;
}

std::string crossRuleError(const AgentSetting& s, const AgentConfig& a, const core::GameConfig& g) {
    const int most = agentSettingMax(s, a, g);
    switch (s.cross) {
    case CrossRule::None:
        break;
    case CrossRule::FitsArena: {
        const int v = s.i(readable(a));
        if (v > most) {
            return "--" + std::string(agentFlagName(s)) + ": " + std::to_string(v) +
                   " zones per side do not fit a " + std::to_string(g.width) + "x" +
                   std::to_string(g.height) + " arena (at most " + std::to_string(most) + ")";
        }
        break;
    }
    case CrossRule::OptionNeedsEgo: {
        const int code = s.code(a);
        if (code > most) {
            return "--" + std::string(agentFlagName(s)) + " " + std::string(s.codeName(code)) +
                   ": only the ego state has an option zone level";
        }
        break;
    }
    }
    return {};
}

std::string agentSettingExpects(const AgentSetting& s) {
    if (s.hi == kUnbounded) {
        return std::string("a number ") + (s.loOpen ? "> " : ">= ") + shortest(s.lo);
    }
    return "a number in " + shortest(s.lo) + ".." + shortest(s.hi);
}

std::optional<double> agentSettingValue(const AgentSetting& s, const AgentConfig& c) {
    AgentConfig& a = readable(c);
    switch (s.type) {
    case AgentSettingType::Int:
        return s.i(a);
    case AgentSettingType::Real:
        return s.r(a);
    case AgentSettingType::Bool:
        return s.b(a) ? 1.0 : 0.0;
    case AgentSettingType::Auto:
        return s.effective != nullptr ? std::optional<double>(s.effective(c)) : s.o(a);
    case AgentSettingType::Choice:
        return s.code(c);
    }
    return std::nullopt;
}

bool sameAgentSetting(const AgentSetting& s, const AgentConfig& a, const AgentConfig& b) {
    return agentSettingValue(s, a) == agentSettingValue(s, b);
}

void copyAgentSetting(const AgentSetting& s, const AgentConfig& from, AgentConfig& to) {
    AgentConfig& f = readable(from);
    switch (s.type) {
    case AgentSettingType::Int:
        s.i(to) = s.i(f);
        break;
    case AgentSettingType::Real:
        s.r(to) = s.r(f);
        break;
    case AgentSettingType::Bool:
        s.b(to) = s.b(f);
        break;
    case AgentSettingType::Auto:
        s.o(to) = s.o(f);
        break;
    case AgentSettingType::Choice:
        s.setCode(to, s.code(from));
        break;
    }
}

std::string agentSettingText(const AgentSetting& s, const AgentConfig& c) {
    const std::optional<double> v = agentSettingValue(s, c);
    switch (s.type) {
    case AgentSettingType::Int:
        return std::to_string(s.i(readable(c)));
    case AgentSettingType::Bool:
        return *v != 0.0 ? "on" : "off";
    case AgentSettingType::Choice:
        return std::string(s.codeName(s.code(c)));
    case AgentSettingType::Real:
    case AgentSettingType::Auto:
        return v ? shortest(*v) : std::string("auto");
    }
    return {};
}

bool parseAgentSetting(const AgentSetting& s, std::string_view text, AgentConfig& c) {
    if (s.type == AgentSettingType::Choice) {
        if (text == "auto") {
            s.setCode(c, -1);
            return true;
        }
        for (int code = 0; code <= s.maxCode; ++code) {
            if (s.codeName(code) == text) {
                s.setCode(c, code);
                return true;
            }
        }
        return false;
    }
    if (s.type != AgentSettingType::Auto) {
        return false;
    }
    if (text == "auto") {
        s.o(c).reset();
        return true;
    }
    double v = -1;
    const char* e = text.data() + text.size();
    const auto r = std::from_chars(text.data(), e, v);
    if (r.ec != std::errc{} || r.ptr != e || !std::isfinite(v) || !agentSettingInRange(s, v)) {
        return false;
    }
    s.o(c) = v;
    return true;
}

std::vector<std::pair<std::string_view, std::string>> describeAgentSettings(const AgentConfig& c) {
    std::vector<std::pair<std::string_view, std::string>> rows;
    for (const AgentSetting& s : kAgentSettings) {
        if (s.infoRow.empty()) {
            continue;
        }
        std::string text(s.info);
        const std::size_t at = text.find("{}");
        if (at != std::string::npos) {
            text.replace(at, 2, agentSettingText(s, c));
        }
        if (rows.empty() || rows.back().first != s.infoRow) {
            rows.emplace_back(s.infoRow, std::move(text));
        } else {
            rows.back().second += s.infoSep;
            rows.back().second += text;
        }
    }
    return rows;
}

} // namespace dodge::agent
