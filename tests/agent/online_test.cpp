// The play-time solver against the paper's full solve on models the engine generates (as the
// benchmarks do), and the 12 x 12 paper state end to end: train, solve, play, re-solve.
#include "dodge/agent/background_solver.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy_solver.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <algorithm>
#include <chrono>
#include <doctest/doctest.h>
#include <string>
#include <thread>
#include <vector>

using namespace dodge;

namespace {

/** The benchmarks' recipe (bench/bench_support.cpp), with fewer ticks so Debug stays quick. */
constexpr std::int64_t kTrainTicks = 150'000;
constexpr std::uint64_t kSeed = 7;

struct Trained {
    core::World world;
    std::unique_ptr<agent::LearningNpc> npc;
    control::Sidestepper player{core::deriveSeed(kSeed, 1)};
    agent::MdpLevel* level = nullptr;
};

std::unique_ptr<Trained> train(agent::StateKind kind, int G, std::int64_t ticks) {
    auto t = std::make_unique<Trained>();
    core::GameConfig gc;
    gc.seed = kSeed;
    gc.width = std::max(gc.width, 4 * G);
    gc.height = std::max(gc.height, 3 * G);
    t->world = core::makeWorld(gc);
    agent::AgentConfig cfg;
    cfg.state = kind;
    cfg.zones = G;
    t->npc = std::make_unique<agent::LearningNpc>(cfg, t->world.arena, kSeed);
    t->npc->setMode(agent::Mode::Fsm);
    agent::play(t->world, t->player, *t->npc, t->npc.get(), ticks);
    t->level = kind == agent::StateKind::Ego ? t->npc->egoLevel() : &t->npc->zoneLevel();
    return t;
}

/** V_pi exactly: V <- R_pi + gamma T_pi V until the max change is below 1e-12. */
Eigen::VectorXd evaluate(const learning::LaplaceModel& model,
                         const learning::Rewards& R,
                         double gamma,
                         const learning::Policy& pi) {
    const auto S = static_cast<Eigen::Index>(model.stateCount());
    Eigen::VectorXd V = Eigen::VectorXd::Zero(S);
    Eigen::VectorXd next(S);
    for (int k = 0; k < 100000; ++k) {
        const double sumV = V.sum();
        for (Eigen::Index s = 0; s < S; ++s) {
            const auto a = pi[static_cast<std::size_t>(s)];
            next[s] = R(s, static_cast<Eigen::Index>(a)) +
                      gamma * model.expectation(static_cast<std::size_t>(s), a, V, sumV);
        }
        const double change = (next - V).cwiseAbs().maxCoeff();
        V.swap(next);
        if (change < 1e-12) {
            break;
        }
    }
    return V;
}

/**
 * The fast policy is as good as the full solve's: its exact value is within the full solve's
 * bound of the full solve's V, and it picks the full solve's action wherever the best Q leads the
 * second by more than twice the bound. Returns the number of states where the policies differ.
 */
std::size_t checkAsGood(const learning::LaplaceModel& model,
                        const learning::Rewards& R,
                        const learning::Policy& fast) {
    learning::ValueIteration full(model, R);
    REQUIRE(full.solve());
    const Eigen::VectorXd Vpi = evaluate(model, R, 0.95, fast);
    CHECK((Vpi - full.values()).cwiseAbs().maxCoeff() <= full.bound());
    std::size_t differ = 0;
    const learning::StateActionMatrix& Q = full.q();
    for (Eigen::Index s = 0; s < Q.rows(); ++s) {
        std::vector<double> row(Q.row(s).begin(), Q.row(s).end());
        std::sort(row.rbegin(), row.rend());
        const auto i = static_cast<std::size_t>(s);
        if (row[0] - row[1] > 2.0 * full.bound()) {
            CHECK(fast[i] == full.policy()[i]);
        }
        differ += fast[i] != full.policy()[i] ? 1 : 0;
    }
    return differ;
}

} // namespace

TEST_CASE("online: the fast policy is as good as the full solve on engine-generated models") {
    for (const agent::StateKind kind : {agent::StateKind::Paper, agent::StateKind::Ego}) {
        auto t = train(kind, 5, kTrainTicks);
        agent::MdpLevel& level = *t->level;
        CAPTURE(level.encoder().name());
        for (const bool alphaOne : {true, false}) {
            CAPTURE(alphaOne);
            agent::AgentConfig cfg = t->npc->config();
            cfg.alpha = alphaOne ? 1.0 : 1.0 / level.numStates();
            const learning::LaplaceModel model(level.experience(), *cfg.alpha);
            const learning::Rewards R = level.solverRewards();
            REQUIRE(model.nonZeros() > 1000);

            // Cold, from V = 0, as the library's solvePolicy.
            const learning::PolicySolution cold = learning::solvePolicy(model, R);
            CHECK(cold.converged);
            checkAsGood(model, R, cold.policy);

            // Warm, as the background worker: the previous solve's V, 100 observations later.
            const agent::SolvedPolicy before = agent::solveExperience(
                level.experience(), level.humanActions(), cfg, true, nullptr, 0);
            const std::uint64_t target = level.experience().recordCount() + 100;
            while (level.experience().recordCount() < target) {
                agent::play(t->world, t->player, *t->npc, t->npc.get(), 1);
            }
            const agent::SolvedPolicy warm = agent::solveExperience(
                level.experience(), level.humanActions(), cfg, true, &before.values, 1);
            CHECK(warm.converged);
            const learning::LaplaceModel now(level.experience(), *cfg.alpha);
            const std::size_t differ = checkAsGood(now, level.solverRewards(), warm.policy);
            const std::string what = std::string(level.encoder().name()) +
                                     (alphaOne ? " alpha=1: " : " alpha=1/S: ") +
                                     std::to_string(differ) + " near-tie states differ of " +
                                     std::to_string(level.numStates()) + ", " +
                                     std::to_string(warm.sweeps) + " warm sweeps";
            MESSAGE(what);
        }
    }
}

TEST_CASE("online: 12 x 12 zones (41 472 paper states) train, solve and play headless") {
    auto t = train(agent::StateKind::Paper, 12, 4000); // a 48 x 36 arena
    agent::LearningNpc& npc = *t->npc;
    REQUIRE(npc.zoneLevel().numStates() == 41472);
    CHECK(npc.observations() > 0);

    npc.computePolicy(t->world.tick); // the paper's Jacobi solve
    REQUIRE(npc.hasPolicy());
    CHECK(npc.zoneLevel().solved()->converged);
    CHECK(npc.zoneLevel().solved()->policy.size() == 41472);

    npc.setMode(agent::Mode::Mdp);
    const std::uint64_t seen = npc.observations();
    const agent::PlayStats st = agent::play(t->world, t->player, npc, &npc, 3000);
    CHECK(st.ticks == 3000);
    CHECK(npc.observations() > seen);
    CHECK(npc.policyMoves() + npc.fallbackMoves() > 0);

    // And a background re-solve (the fast solver, warm-started) at this size.
    agent::BackgroundSolver solver(npc);
    agent::play(t->world, t->player, npc, &npc, 200);
    REQUIRE(solver.submit(true, t->world.tick));
    bool installed = false;
    for (int i = 0; i < 6000 && !installed; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        installed = solver.install();
    }
    REQUIRE(installed);
    CHECK(npc.zoneLevel().solved()->converged);
    CHECK(npc.zoneLevel().solved()->tickAtSolve == t->world.tick);
}
