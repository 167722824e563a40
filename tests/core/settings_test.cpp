/** @file The game settings' table (core/settings.hpp) and every reader that is made from it. */
#include "dodge/app/options.hpp"
#include "dodge/control/script.hpp"
#include "dodge/core/settings.hpp"
#include "dodge/persist/save_codec.hpp"
#include "support/game_flags.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <doctest/doctest.h>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace dodge;

namespace {

/** The flags' verdict on `--NAME VALUE`: nullopt when accepted, else the error. */
std::optional<std::string> flagError(const core::GameSetting& s, const std::string& value) {
    app::GameOptions o;
    return test::parseGameFlags({"--" + std::string(s.name), value}, o);
}

bool scriptAccepts(const core::GameSetting& s, const std::string& value) {
    return control::parseScript("@" + std::string(s.name) + " " + value + "\n", "t").ok();
}

/** A value of the row at its lower or upper bound, as text. */
std::string bound(const core::GameSetting& s, bool upper, int offset = 0) {
    if (s.type == core::SettingType::Size) {
        return std::to_string((upper ? s.hi : s.lo) + offset) + "x" +
               std::to_string((upper ? s.hi2 : s.lo2) + offset);
    }
    return std::to_string((upper ? s.hi : s.lo) + offset);
}

} // namespace

TEST_CASE("settings: the table is well formed") {
    std::set<std::string_view> names;
    std::set<int> slots;
    const core::GameConfig defaults;
    for (const core::GameSetting& s : core::kGameSettings) {
        CAPTURE(s.name);
        CHECK(names.insert(s.name).second);
        CHECK(slots.insert(s.saveSlot).second);
        CHECK(core::settingInRange(s, defaults)); // the member's default is allowed
        CHECK_FALSE(s.label.empty());
        CHECK(s.info.find("{}") != std::string_view::npos);
        // The default's text parses back to the default.
        core::GameConfig c;
        CHECK(core::parseSetting(s, core::settingText(s, defaults), c));
        CHECK(c == defaults);
    }
    // The save slots are 0..N-1, so kGameSaveOrder visits every row once.
    CHECK(*slots.begin() == 0);
    CHECK(*slots.rbegin() == static_cast<int>(core::kGameSettingCount) - 1);
}

TEST_CASE("settings: flags and script directives accept exactly the row's range") {
    int compared = 0;
    for (const core::GameSetting& s : core::kGameSettings) {
        if (s.type == core::SettingType::Seed) {
            continue; // 0..2^64-1: tests/app/options_test.cpp and script_test.cpp
        }
        CAPTURE(s.name);
        const bool flag = (s.use & core::kUseFlag) != 0;
        const bool directive = (s.use & core::kUseDirective) != 0;
        for (const auto& [text, good] :
             std::vector<std::pair<std::string, bool>>{{bound(s, false), true},
                                                       {bound(s, true), true},
                                                       {bound(s, true, 1), false},
                                                       {bound(s, false, -1), false}}) {
            CAPTURE(text);
            if (flag) {
                CHECK(flagError(s, text).has_value() == !good);
            }
            if (directive) {
                CHECK(scriptAccepts(s, text) == good);
            }
            compared += flag && directive ? 1 : 0;
        }
    }
    CHECK(compared >= 4 * 6); // arena, obstacles, cooldown, ball-speed, score-limit, time-limit
    // A script is refused like the flag (issue 14's examples).
    for (const char* line : {"@cooldown 0", "@ball-speed 200", "@obstacles 5000", "@arena 2x2"}) {
        CAPTURE(line);
        CHECK_FALSE(control::parseScript(std::string(line) + "\n", "t").ok());
    }
}

TEST_CASE("settings: a save refuses what the flags refuse") {
    // Every saved row, one past its upper bound in an otherwise good save: the decoder refuses
    // it and names the row's label.
    for (const core::GameSetting& s : core::kGameSettings) {
        if ((s.use & core::kUseSave) == 0 || s.type == core::SettingType::Seed) {
            continue;
        }
        CAPTURE(s.name);
        persist::SaveData d;
        d.agent.state = agent::StateKind::Paper;
        d.levels.push_back(persist::SavedLevel{});
        d.levels.back().kind = persist::LevelKind::Zone;
        d.game.*s.member = static_cast<int>(s.hi + 1);
        const persist::DecodeResult r =
            persist::decodeFile(persist::encodeFile(d, persist::kFormatMinor, false));
        REQUIRE_FALSE(r.ok());
        CHECK(r.problem.find(std::string(s.label)) != std::string::npos);
    }
}

TEST_CASE("settings: directives round-trip through the recording header") {
    core::GameConfig c;
    for (const core::GameSetting& s : core::kGameSettings) {
        if (s.type == core::SettingType::Int) {
            c.*s.member = static_cast<int>(s.hi); // every value differs from its default
        }
    }
    c.seed = 987654321;
    c.width = 31;
    c.height = 17;
    std::ostringstream out;
    {
        control::ScriptWriter w(out);
        w.header(control::directivesFromConfig(c));
    }
    const control::ParseResult parsed = control::parseScript(out.str(), "t");
    REQUIRE(parsed.ok());
    core::GameConfig back;
    control::applyDirectives(parsed.script().directives(), back);
    CHECK(back == c);
    // One line per directive row, in the table's order.
    std::string expected = "# dodgeball script 1\n";
    for (const core::GameSetting& s : core::kGameSettings) {
        if ((s.use & core::kUseDirective) != 0) {
            expected += "@" + std::string(s.name) + " " + core::settingText(s, c) + "\n";
        }
    }
    CHECK(out.str() == expected);
}

// `--ticks` took 0..2^40 and `@ticks` 1..2^31-1; `--tps` was CLI11's number (1e3 passed) and
// `@tps` its own parser. Now one range (core::kMaxRunTicks) and one parser (core::parseTps).
TEST_CASE("settings: @ticks takes --ticks's range, --tps and @tps one parser") {
    for (const char* ticks : {"0", "1", "2147483648", "1099511627776"}) {
        CAPTURE(ticks);
        const control::ParseResult r =
            control::parseScript(std::string("@ticks ") + ticks + "\n", "t");
        REQUIRE(r.ok());
        CHECK(r.script().directives().ticks == std::stoll(ticks));
    }
    CHECK_FALSE(control::parseScript("@ticks 1099511627777\n", "t").ok());
    CHECK(core::kMaxRunTicks == std::int64_t{1} << 40);
    for (const char* tps :
         {"1", "12.5", "1000", ".5", "0.5", "1000.5", "1e3", "+5", "nan", "", "12.5.1"}) {
        CAPTURE(tps);
        CLI::App cli;
        app::GameOptions o;
        app::addGameFlags(cli, o);
        bool flag = true;
        try {
            cli.parse(std::vector<std::string>{tps, "--tps"});
        } catch (const CLI::ParseError&) {
            flag = false;
        }
        const control::ParseResult r = control::parseScript(std::string("@tps ") + tps + "\n", "t");
        double parsed = 0;
        CHECK(flag == core::parseTps(tps, parsed));
        CHECK(r.ok() == flag);
        if (flag) {
            CHECK(o.tps == parsed);
            CHECK(r.script().directives().tps == parsed);
        }
    }
}
