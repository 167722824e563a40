/** @file The settings tables in docs/SCRIPTS.md and docs/SAVES.md are the code's tables, rendered.
 */
#include "dodge/agent/agent_settings.hpp"
#include "dodge/control/script.hpp"
#include "dodge/core/settings.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <string>

using namespace dodge;

namespace {

std::string readDoc(const std::string& name) {
    std::ifstream in(std::string(DODGE_SOURCE_DIR) + "/docs/" + name, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/** The doc holds `table` exactly, as a whole block: a blank line before it and after it. */
void checkHolds(const std::string& doc, const std::string& table, const std::string& name) {
    INFO(name << " must hold exactly this table (paste it over the old one):\n" << table);
    CHECK(doc.find("\n\n" + table + "\n\n") != std::string::npos);
}

/** A learner row's range as docs/SAVES.md writes it. */
std::string agentRange(const agent::AgentSetting& s) {
    using agent::AgentSettingType;
    switch (s.type) {
    case AgentSettingType::Bool:
        return "on or off";
    case AgentSettingType::Choice: {
        std::string t = fmt::format("{}", s.choices);
        for (std::size_t at = t.find(','); at != std::string::npos; at = t.find(',', at + 2)) {
            t.replace(at, 1, ", ");
        }
        return t;
    }
    case AgentSettingType::Int:
    case AgentSettingType::Real:
    case AgentSettingType::Auto: {
        std::string t;
        if (s.zeroOr > 0) {
            t = fmt::format("0 or {}..{}", s.zeroOr, s.hi);
        } else if (s.hi == agent::kUnbounded) {
            t = fmt::format("{} {}", s.loOpen ? ">" : ">=", s.lo);
        } else if (s.loOpen) {
            t = fmt::format("({}, {}]", s.lo, s.hi);
        } else {
            t = fmt::format("{}..{}", s.lo, s.hi);
        }
        return s.type == AgentSettingType::Auto ? t + " or auto" : t;
    }
    }
    return {};
}

} // namespace

TEST_CASE("settings docs: SCRIPTS.md's directive table is the parser's") {
    std::string table = "| directive | value | sets |\n| --- | --- | --- |\n";
    for (const control::DirectiveDoc& d : control::directiveDocs()) {
        table += fmt::format("| `@{}` | {} | {} |\n", d.name, d.expects, d.help);
    }
    table.pop_back();
    checkHolds(readDoc("SCRIPTS.md"), table, "docs/SCRIPTS.md");
}

TEST_CASE("settings docs: SAVES.md's limits table is the settings tables") {
    std::string table = "| setting | range |\n| --- | --- |\n";
    for (const std::size_t i : core::kGameSaveOrder) {
        const core::GameSetting& s = core::kGameSettings[i];
        if ((s.use & core::kUseSave) != 0) {
            table += fmt::format("| {} | {} |\n", s.label, core::settingExpects(s));
        }
    }
    for (const agent::AgentSetting& s : agent::kAgentSettings) {
        if ((s.use & agent::kAgentSave) != 0) {
            table += fmt::format("| {} | {} |\n", s.label, agentRange(s));
        }
    }
    table.pop_back();
    checkHolds(readDoc("SAVES.md"), table, "docs/SAVES.md");
}
