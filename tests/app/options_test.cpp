/** @file The shared flags: defaults that depend on the state, and the checks every flag gets. */
#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/options.hpp"
#include "support/game_flags.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <doctest/doctest.h>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

using namespace dodge;

namespace {
const auto parseGame = test::parseGameFlagsOrThrow; // a CLI11 error is thrown
} // namespace

TEST_CASE("the zone record rule defaults to the state's own: change for paper, option for ego") {
    CHECK(agent::AgentConfig{}.zoneRecordRule() == agent::RecordRule::Option); // ego, the default
    agent::AgentConfig paper;
    paper.state = agent::StateKind::Paper;
    CHECK(paper.zoneRecordRule() == agent::RecordRule::Change); // as in the paper
    paper.zoneRecord = agent::RecordRule::Tick;
    CHECK(paper.zoneRecordRule() == agent::RecordRule::Tick); // an explicit rule wins

    for (const auto& [args, state, rule] :
         std::vector<std::tuple<std::vector<std::string>, agent::StateKind, agent::RecordRule>>{
             {{}, agent::StateKind::Ego, agent::RecordRule::Option},
             {{"--record-rule", "tick"}, agent::StateKind::Ego, agent::RecordRule::Tick},
             {{"--state", "paper"}, agent::StateKind::Paper, agent::RecordRule::Change},
             {{"--record-rule", "auto", "--state", "paper"},
              agent::StateKind::Paper,
              agent::RecordRule::Change},
             {{"--record-rule", "change"}, agent::StateKind::Ego, agent::RecordRule::Change},
             {{"--record-rule", "tick", "--state", "paper"},
              agent::StateKind::Paper,
              agent::RecordRule::Tick}}) {
        app::GameOptions o;
        REQUIRE_FALSE(parseGame(args, o).has_value());
        CHECK(o.agent.state == state);
        CHECK(o.agent.zoneRecordRule() == rule);
        // The NPC's zone level is built with that rule.
        core::GameConfig gc;
        const core::World w = core::makeWorld(gc);
        const agent::LearningNpc npc(o.agent, w.arena, 1);
        CHECK(npc.zoneLevel().recordRule() == rule);
    }
    app::GameOptions bad;
    CHECK_THROWS_AS(parseGame({"--record-rule", "sometimes"}, bad), CLI::ValidationError);
}
