/** @file The real binary's parser errors (issue 12, item 7): the `dodgeball:` prefix, and the
 *  wording of the flags whose range has an open end. */
#include "dodge/agent/agent_settings.hpp"
#include "dodge/app/options.hpp"
#include "support/run_binary.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using Run = dodge::test::BinaryRun;

Run runBinary(const std::string& args) {
    return dodge::test::runBinary(args, "cli_errors");
}

} // namespace

TEST_CASE("cli: parser errors start with 'dodgeball:' and exit 2") {
    for (const char* args : {"--bogus",
                             "--cooldown 0",
                             "--gamma 0",
                             "--state nope",
                             "save info",
                             "mdp export --level nope --save x"}) {
        CAPTURE(args);
        const Run r = runBinary(args);
        CHECK(r.code == 2);
        CHECK(r.err.rfind("dodgeball: ", 0) == 0);
    }
}

TEST_CASE("cli: --reward learned needs the option zone level, an unknown reward is refused") {
    for (const char* args :
         {"--state paper --reward learned",
          "--reward learned --record-rule tick",
          "experiment --state paper --reward learned -q -o /tmp/dodge-never-written"}) {
        CAPTURE(args);
        const Run r = runBinary(args);
        CHECK(r.code == 2);
        CHECK(r.err.find("--reward learned: only the option zone level learns a reward") !=
              std::string::npos);
    }
    const Run bad = runBinary("--reward taught");
    CHECK(bad.code == 2);
    CHECK(bad.err.find("--reward") != std::string::npos);
}

TEST_CASE("cli: --gamma 0 says that 0 is excluded") {
    const Run r = runBinary("--gamma 0");
    CHECK(r.err.find("(0, 1]") != std::string::npos);
    CHECK(r.err.find("not in range 0") == std::string::npos); // CLI::Range's misleading text
    dodge::app::GameOptions o;
    CLI::App cli;
    dodge::app::addAgentFlags(cli, o);
    CHECK_NOTHROW(cli.parse(std::vector<std::string>{"1", "--gamma"}));
    CHECK(o.agent.gamma == 1.0);
    CHECK_THROWS_AS(cli.parse(std::vector<std::string>{"1.5", "--gamma"}), CLI::ValidationError);
}

// Commit 4a73144: `dodgeball experiment` had its own copy of the learner flags, without the NaN
// and inf checks (--gamma nan was accepted). Both commands now register them once
// (app::addLearnerFlags): every real-valued learner flag refuses nan and inf in both, naming
// itself, and exits 2 before anything runs.
TEST_CASE("cli: the game and experiment refuse nan and inf for every real learner flag") {
    int checked = 0;
    for (const std::size_t i : dodge::agent::agentFlagOrder()) {
        const dodge::agent::AgentSetting& s = dodge::agent::kAgentSettings[i];
        if (s.type != dodge::agent::AgentSettingType::Real &&
            s.type != dodge::agent::AgentSettingType::Auto) {
            continue;
        }
        const std::string flag = "--" + std::string(dodge::agent::agentFlagName(s));
        for (const char* value : {"nan", "inf"}) {
            for (const char* command : {"", "experiment -q -o /nonexistent/dodge "}) {
                const std::string args = command + flag + " " + value;
                CAPTURE(args);
                const Run r = runBinary(args);
                CHECK(r.code == 2);
                CHECK(r.err.rfind("dodgeball", 0) == 0);
                CHECK(r.err.find(flag) != std::string::npos);
            }
        }
        ++checked;
    }
    CHECK(checked >= 8); // gamma, epsilon, alpha, the rewards, half-life, ...
    // The game's own online flag too.
    const Run kl = runBinary("--kl-threshold nan");
    CHECK(kl.code == 2);
    CHECK(kl.err.find("--kl-threshold") != std::string::npos);
}

// `mdp solve --gamma/--epsilon/--alpha` and `experiment --fsm-mistakes` declared their own
// ranges (`mdp solve --epsilon 5` ran while the game refuses epsilon > 1): they now check the
// learner rows' ranges, so each refuses exactly what the game's flag (or a save) refuses.
TEST_CASE("cli: mdp solve and experiment --fsm-mistakes check the learner rows' ranges") {
    const auto refused = [](const std::string& args, const std::string& flag) {
        const Run r = runBinary(args);
        return r.code == 2 && r.err.find(flag) != std::string::npos;
    };
    struct Probe {
        const char* flag;
        const char* row;
    };
    for (const Probe p :
         {Probe{"--gamma", "gamma"}, Probe{"--epsilon", "epsilon"}, Probe{"--alpha", "alpha"}}) {
        const dodge::agent::AgentSetting* s = dodge::agent::findAgentSetting(p.row);
        REQUIRE(s != nullptr);
        for (const char* value : {"5", "1", "1e-13", "0", "-1", "0.5"}) {
            const double v = std::stod(value);
            const bool inRange = dodge::agent::agentSettingInRange(*s, v);
            const std::string args =
                std::string("mdp solve /nonexistent/dodge.mdp ") + p.flag + " " + value;
            CAPTURE(args);
            CHECK(refused(args, p.flag) == !inRange);
        }
    }
    const dodge::agent::AgentSetting* fsm = dodge::agent::findAgentSetting("fsm mistake rate");
    REQUIRE(fsm != nullptr);
    const std::string experiment = "experiment -q -o /nonexistent/dodge --seeds 1 --train-ticks 1 "
                                   "--eval-ticks 1 --state paper --fsm-mistakes ";
    CHECK(refused(experiment + std::to_string(fsm->hi + 0.5), "--fsm-mistakes"));
    CHECK(refused(experiment + std::to_string(fsm->lo - 0.5), "--fsm-mistakes"));
    CHECK_FALSE(refused(experiment + std::to_string(fsm->hi), "--fsm-mistakes"));
}
