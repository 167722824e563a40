/** @file The run settings outside the two configs (app::kRunSettings: --mode, --train-ticks,
 *  --tps, --kl-threshold, --min-solve-interval, the experiment's --eval-ticks): the game's
 *  flags, finalize(), the experiment's flags, the headless JSON, the recording's session line
 *  and the defaults follow each row. */
#include "dodge/agent/agent_config.hpp"
#include "dodge/app/experiment.hpp"
#include "dodge/app/options.hpp"
#include "dodge/app/session.hpp"
#include "support/game_flags.hpp"
#include "support/run_binary.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <optional>
#include <stdexcept>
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
            if ((s.use & app::kRunGameFlag) == 0) {
                break; // the experiment's --eval-ticks only
            }
            app::GameOptions o;
            REQUIRE_FALSE(parseGame({flag, std::to_string(v)}, o).has_value());
            CHECK(o.*s.ticks == v);
        }
        for (const std::int64_t v : {s.lo - 1, s.hi + 1}) {
            if ((s.use & app::kRunGameFlag) == 0) {
                break;
            }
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
    // The experiment's defaults are its rows' (a name that is not one is a programming error).
    CHECK(app::experimentRunDefault("train-ticks") ==
          app::findRunSetting("train-ticks")->experimentDef);
    CHECK_THROWS_AS((void)app::experimentRunDefault("mode"), std::logic_error);
    CHECK_THROWS_AS((void)app::experimentRunDefault("bogus"), std::logic_error);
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
                                  "experiment -q --eval-ticks 0",
                                  "--headless --ticks 1 --tps 0",
                                  "--headless --ticks 1 --kl-threshold -1",
                                  "--headless --ticks 1 --min-solve-interval 0",
                                  std::string("--headless --ticks 1 --mode nope")}) {
        CAPTURE(args);
        const dodge::test::BinaryRun r = dodge::test::runBinary(args, "run_settings");
        CHECK(r.code == 2);
        CHECK(r.err.rfind("dodgeball: ", 0) == 0);
    }
}

namespace {

/** The texts a row's flag and session line are tried with: its range's ends, just past them,
 *  and forms one parser might take and the other not. */
std::vector<std::string> sampleTexts(const app::RunSetting& s) {
    switch (s.type) {
    case app::RunSettingType::Ticks:
        return {std::to_string(s.lo),
                std::to_string(s.hi),
                std::to_string(s.lo - 1),
                std::to_string(s.hi + 1),
                "1.5",
                "x"};
    case app::RunSettingType::Real:
    case app::RunSettingType::Tps:
        return {fmt::format("{}", s.realLo),
                fmt::format("{}", s.realHi),
                fmt::format("{}", s.realLo - 0.5),
                fmt::format("{}", s.realHi + 0.5),
                "1e1",
                "nan",
                "inf",
                "x"};
    case app::RunSettingType::Choice:
    case app::RunSettingType::Bool:
        break;
    }
    return {};
}

/** Does the game's flag `--NAME=text` take `text`? */
bool flagTakes(const app::RunSetting& s, const std::string& text) {
    app::GameOptions o;
    return !parseGame({"--" + std::string(s.name) + "=" + text}, o).has_value();
}

} // namespace

TEST_CASE("run settings: a number row's game flag and session line take the same texts") {
    int rows = 0;
    for (const app::RunSetting& s : app::kRunSettings) {
        if ((s.use & app::kRunGameFlag) == 0 || (s.use & app::kRunSession) == 0 ||
            s.type == app::RunSettingType::Choice) {
            continue;
        }
        CAPTURE(s.name);
        ++rows;
        int refused = 0;
        for (const std::string& text : sampleTexts(s)) {
            CAPTURE(text);
            app::RunOptions r;
            const bool session = app::runSettingFromText(s, text, r);
            CHECK(flagTakes(s, text) == session);
            refused += session ? 0 : 1;
        }
        CHECK(refused >= 3); // past each end at least
        // Just past the ends: refused by both (the flag refused these; the session line took
        // any number for tps=, kl= and interval= before the rows).
        app::RunOptions r;
        if (s.type == app::RunSettingType::Ticks) {
            CHECK_FALSE(app::runSettingFromText(s, std::to_string(s.lo - 1), r));
            CHECK_FALSE(app::runSettingFromText(s, std::to_string(s.hi + 1), r));
        } else {
            CHECK_FALSE(app::runSettingFromText(s, fmt::format("{}", s.realLo - 0.5), r));
            CHECK_FALSE(app::runSettingFromText(s, fmt::format("{}", s.realHi + 0.5), r));
        }
    }
    CHECK(rows == 4); // train-ticks, tps, kl-threshold, min-solve-interval
}

TEST_CASE("run settings: the session line writes each value so that it reads back the same") {
    app::Session::Options so;
    so.mode = agent::Mode::Hybrid;
    so.trainTicks = 1234;
    so.tps = 12.5;
    so.background = true;
    so.klThreshold = 1e-5;
    so.minSolveInterval = 7;
    app::RunOptions back;
    std::vector<std::string> keys;
    for (const app::RunSetting& s : app::kRunSettings) {
        if ((s.use & app::kRunSession) == 0) {
            continue;
        }
        const std::string text = app::runSettingText(s, so);
        CAPTURE(s.name);
        CAPTURE(text);
        CHECK(app::runSettingFromText(s, text, back));
        keys.emplace_back(s.session);
    }
    CHECK(back.mode == so.mode);
    CHECK(back.trainTicks == so.trainTicks);
    CHECK(back.tps == so.tps);
    CHECK(back.background == so.background);
    CHECK(back.klThreshold == so.klThreshold);
    CHECK(back.minSolveInterval == so.minSolveInterval);
    // The session line's keys, in the order recordings have always had them.
    CHECK(keys == std::vector<std::string>{"mode", "train", "tps", "background", "kl", "interval"});
    app::RunOptions r;
    CHECK_FALSE(app::runSettingFromText(*app::findRunSetting("background"), "2", r));
    CHECK_FALSE(app::runSettingFromText(*app::findRunSetting("mode"), "nope", r));
}

TEST_CASE("run settings: every default is its row's: GameOptions, Session::Options, experiment") {
    app::GameOptions o;
    REQUIRE_FALSE(parseGame({}, o).has_value()); // the flags' defaults are the members'
    const app::Session::Options so;
    for (const app::RunSetting& s : app::kRunSettings) {
        CAPTURE(s.name);
        switch (s.type) {
        case app::RunSettingType::Choice:
            CHECK(o.*s.text == s.defaultText);
            CHECK(s.valueName(o) == s.defaultText);
            CHECK(s.valueName(so) == s.defaultText);
            break;
        case app::RunSettingType::Ticks:
            if (s.ticks != nullptr) {
                CHECK(o.*s.ticks == static_cast<std::int64_t>(s.def));
                CHECK(so.*s.ticks == static_cast<std::int64_t>(s.def));
            }
            break;
        case app::RunSettingType::Real:
        case app::RunSettingType::Tps:
            CHECK(o.*s.real == s.def);
            CHECK(so.*s.real == s.def);
            break;
        case app::RunSettingType::Bool:
            CHECK(o.*s.flag == (s.def != 0));
            CHECK(so.*s.flag == (s.def != 0));
            break;
        }
    }
    CHECK(o.trainTicks == 600); // the values the game has always had
    CHECK(o.tps == 10.0);
    CHECK(o.klThreshold == 0.02);
    CHECK(o.minSolveInterval == 20);
    CHECK(o.mode == agent::Mode::Mdp);
    CHECK_FALSE(so.background);
    const app::ExperimentOptions e;
    CHECK(e.trainTicks == app::findRunSetting("train-ticks")->experimentDef);
    CHECK(e.evalTicks == app::findRunSetting("eval-ticks")->experimentDef);
    CHECK(e.trainTicks == 20000);
    CHECK(e.evalTicks == 20000);
}
