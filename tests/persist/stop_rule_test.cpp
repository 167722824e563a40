// Which stopping rule produced a solve: set by the solver, kept through a save that does not
// store it (persist::savedStopRule), and said by `save info`.
#include "dodge/agent/mdp_level.hpp"
#include "dodge/app/save_session.hpp"
#include "dodge/learning/value_iteration.hpp"
#include "persist_support.hpp"

#include <doctest/doctest.h>
#include <sstream>
#include <string>

using namespace dodge;
using learning::StopRule;

namespace {

agent::AgentConfig paperConfig() {
    agent::AgentConfig paper;
    paper.state = agent::StateKind::Paper;
    paper.zones = 4;
    paper.alpha = 0.01;
    return paper;
}

/** The zone level's solve after encode, decode and restore. */
agent::SolvedPolicy throughSave(const agent::LearningNpc& npc, const core::GameConfig& game) {
    const persist::DecodeResult decoded =
        persist::decodeFile(persist::encodeFile(test::snapshotOf(npc, game)));
    REQUIRE_MESSAGE(decoded.ok(), decoded.problem);
    auto loaded = persist::restore(*decoded.data, core::makeWorld(game).arena, game.seed);
    REQUIRE(loaded->zoneLevel().solved());
    return *loaded->zoneLevel().solved();
}

std::string saveInfo(const agent::LearningNpc& npc, const core::GameConfig& game) {
    const test::ScratchDir dir("stop_rule");
    const std::string path = dir.file("s.dbsave");
    test::writeBytes(path, persist::encodeFile(test::snapshotOf(npc, game)));
    std::ostringstream out;
    std::ostringstream err;
    CHECK(app::runSaveInfo(path, out, err) == 0);
    return out.str();
}

} // namespace

TEST_CASE("stop rule: the thresholds and bounds of the two rules") {
    CHECK(learning::stopThreshold(StopRule::MaxNorm, 1e-6, 0.95) == 1e-6);
    CHECK(learning::stopThreshold(StopRule::Span, 1e-6, 0.95) ==
          doctest::Approx(1e-6 * 0.05 / 0.95));
    CHECK(learning::stopBound(StopRule::MaxNorm, 1e-6, 0.95) ==
          doctest::Approx(2 * 1e-6 * 0.95 / 0.05));
    CHECK(learning::stopBound(StopRule::MaxNorm, 1e-6, 0.95) == learning::valueBound(1e-6, 0.95));
    CHECK(learning::stopBound(StopRule::Span, 1e-6, 0.95) == 1e-6);
    CHECK(learning::stopThreshold(StopRule::Span, 1e-6, 1.0) == 0.0);
}

TEST_CASE("stop rule: each solver says its rule, and a save keeps it without storing it") {
    const core::GameConfig game = test::smallGame();
    const agent::AgentConfig paper = paperConfig();
    auto npc = test::trainNpc(game, paper, 3000);
    agent::MdpLevel& level = npc->zoneLevel();
    REQUIRE(level.solved());
    REQUIRE_FALSE(paper.actingSolver());

    // The paper's value iteration (`c`, the end of training): the max norm.
    const agent::SolvedPolicy paperSolve = *level.solved();
    CHECK(paperSolve.stopRule == StopRule::MaxNorm);
    CHECK(paperSolve.bound == learning::valueBound(paper.epsilon, paper.gamma));
    CHECK(paperSolve.residual <= paper.epsilon);
    agent::SolvedPolicy loaded = throughSave(*npc, game);
    CHECK(loaded.stopRule == StopRule::MaxNorm);
    CHECK(loaded.bound == paperSolve.bound);
    CHECK(loaded.residual == paperSolve.residual);
    const std::string maxInfo = saveInfo(*npc, game);
    CHECK(maxInfo.find("max-norm residual") != std::string::npos);
    CHECK(maxInfo.find("|V - V*| < 3.8e-05") != std::string::npos);
    CHECK(maxInfo.find("span ") == std::string::npos);

    // The background solver's (fast: solvePolicy, the span rule), installed as a worker would.
    const agent::SolvedPolicy spanSolve = agent::solveExperience(
        level.experience(), level.humanActions(), paper, true, &paperSolve.values, 1);
    CHECK(spanSolve.stopRule == StopRule::Span);
    CHECK(spanSolve.bound == paper.epsilon);
    REQUIRE(spanSolve.converged);
    CHECK(spanSolve.residual < learning::spanThreshold(paper.epsilon, paper.gamma));
    level.setSolved(spanSolve);
    loaded = throughSave(*npc, game);
    CHECK(loaded.stopRule == StopRule::Span);
    CHECK(loaded.bound == paper.epsilon);
    CHECK(loaded.residual == spanSolve.residual);
    const std::string spanInfo = saveInfo(*npc, game);
    CHECK(spanInfo.find("span " + persist::formatNumber(spanSolve.residual)) != std::string::npos);
    CHECK(spanInfo.find("within 1e-06 of optimal") != std::string::npos);
    CHECK(spanInfo.find("max-norm") == std::string::npos);

    // A cold span solve, from V = 0, reads as one too.
    const agent::SolvedPolicy cold =
        agent::solveExperience(level.experience(), level.humanActions(), paper, true, nullptr, 1);
    level.setSolved(cold);
    CHECK(throughSave(*npc, game).stopRule == StopRule::Span);
}

TEST_CASE("stop rule: the acting solver stops on the max norm, through a save too") {
    const core::GameConfig game = test::smallGame();
    const agent::AgentConfig ego; // the default: options and the soft policy
    REQUIRE(ego.actingSolver());
    auto npc = test::trainNpc(game, ego, 3000);
    REQUIRE(npc->zoneLevel().solved());
    CHECK(npc->zoneLevel().solved()->stopRule == StopRule::MaxNorm);
    const agent::SolvedPolicy fast =
        agent::solveExperience(npc->zoneLevel().experience(),
                               npc->zoneLevel().humanActions(),
                               ego,
                               true,
                               nullptr,
                               1,
                               nullptr,
                               &npc->zoneLevel().shape(),
                               ego.zoneOptions() ? &npc->zoneLevel().optionStats() : nullptr);
    CHECK(fast.stopRule == StopRule::MaxNorm); // the acting solver, even for the worker
    CHECK(throughSave(*npc, game).stopRule == StopRule::MaxNorm);
}
