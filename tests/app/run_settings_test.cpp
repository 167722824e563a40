/** @file The run settings outside the two configs (app::kRunSettings: --mode, --train-ticks):
 *  the game's flags, finalize(), the experiment's flag and the headless JSON follow each row. */
#include "dodge/agent/agent_config.hpp"
#include "dodge/app/options.hpp"
#include "support/game_flags.hpp"
#include "support/run_binary.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <doctest/doctest.h>
#include <optional>
#include <string>
#include <vector>

using namespace dodge;

namespace {

const auto parseGame = test::parseGameFlags; // the CLI11 or finalize error, if any

/** Parse `--NAME text` with the experiment's flag of row `name`: accepted? */
bool experimentTakes(std::string_view name, const std::string& text, std::int64_t& ticks) {
    CLI::App cli;
    app::addExperimentRunFlag(cli, name, ticks);
    try {
        cli.parse(std::vector<std::string>{text, "--" + std::string(name)});
    } catch (const CLI::ParseError&) {
        return false;
    }
    return true;
}

} // namespace

TEST_CASE("run settings: a Ticks row's game and experiment flags take exactly its range") {
    for (const app::RunSetting& s : app::kRunSettings) {
        if (s.type != app::RunSettingType::Ticks) {
            continue;
        }
        CAPTURE(s.name);
        const std::string flag = "--" + std::string(s.name);
        for (const std::int64_t v : {s.lo, s.hi}) {
            app::GameOptions o;
            REQUIRE_FALSE(parseGame({flag, std::to_string(v)}, o).has_value());
            CHECK(o.*s.ticks == v);
        }
        for (const std::int64_t v : {s.lo - 1, s.hi + 1}) {
            app::GameOptions o;
            CHECK(parseGame({flag, std::to_string(v)}, o).has_value());
        }
        if ((s.use & app::kRunExperimentFlag) == 0) {
            continue;
        }
        std::int64_t ticks = -7;
        for (const std::int64_t v : {s.lo, s.hi}) {
            CHECK(experimentTakes(s.name, std::to_string(v), ticks));
            CHECK(ticks == v);
        }
        for (const std::int64_t v : {s.lo - 1, s.hi + 1}) {
            CHECK_FALSE(experimentTakes(s.name, std::to_string(v), ticks));
        }
    }
    std::int64_t ticks = 0;
    CHECK_THROWS_AS((void)experimentTakes("mode", "mdp", ticks), std::logic_error); // not Ticks
}

TEST_CASE("run settings: a Choice row takes each of its names and nothing else") {
    for (const app::RunSetting& s : app::kRunSettings) {
        if (s.type != app::RunSettingType::Choice) {
            continue;
        }
        CAPTURE(s.name);
        const std::string flag = "--" + std::string(s.name);
        std::string_view list = s.choices;
        int names = 0;
        while (!list.empty()) {
            const std::size_t comma = list.find(',');
            const std::string name(list.substr(0, comma));
            list = comma == std::string_view::npos ? std::string_view() : list.substr(comma + 1);
            CAPTURE(name);
            app::GameOptions o;
            REQUIRE_FALSE(parseGame({flag, name}, o).has_value());
            CHECK(s.valueName(o) == name); // what the headless JSON prints
            ++names;
        }
        CHECK(names > 1);
        app::GameOptions o;
        CHECK(parseGame({flag, "nope"}, o).has_value());
        // Set without the parser (a caller filling GameOptions): finalize() refuses it.
        app::GameOptions direct;
        direct.*s.text = "nope";
        const core::Status done = app::finalize(direct);
        REQUIRE_FALSE(done);
        CHECK(done.message() == "--" + std::string(s.name) + ": expected one of " +
                                    std::string(s.choices) + ", got 'nope'");
    }
    // The mode row's names are agent::parseMode's.
    const app::RunSetting* mode = app::findRunSetting("mode");
    REQUIRE(mode != nullptr);
    app::GameOptions o;
    REQUIRE_FALSE(parseGame({"--mode", "mdp-fsm"}, o).has_value());
    CHECK(o.mode == agent::Mode::MdpFsm);
    CHECK(app::findRunSetting("bogus") == nullptr);
}

TEST_CASE("run settings: the binary's game and experiment flags refuse one past the range") {
    const app::RunSetting* train = app::findRunSetting("train-ticks");
    REQUIRE(train != nullptr);
    const std::string past = std::to_string(train->hi + 1);
    for (const std::string& args :
         std::vector<std::string>{"--headless --ticks 1 --train-ticks " + past,
                                  "experiment -q --train-ticks " + past,
                                  "--headless --ticks 1 --train-ticks -1",
                                  "experiment -q --train-ticks -1",
                                  std::string("--headless --ticks 1 --mode nope")}) {
        CAPTURE(args);
        const dodge::test::BinaryRun r = dodge::test::runBinary(args, "run_settings");
        CHECK(r.code == 2);
        CHECK(r.err.rfind("dodgeball: ", 0) == 0);
    }
}
