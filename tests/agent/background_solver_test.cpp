// The online re-solve: the divergence trigger is exact and behaves, the worker's journal-replayed
// copy matches the game's counts, and its fast policy agrees with the paper's Jacobi solve.
#include "dodge/agent/background_solver.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/model_divergence.hpp"

#include <chrono>
#include <cmath>
#include <doctest/doctest.h>
#include <thread>

using namespace dodge;

namespace {
/** Dense KL(T_now(s,a,.) || T_then(s,a,.)) straight from the definition. */
double denseKl(const learning::Experience& now,
               const learning::Experience& then,
               std::size_t s,
               std::size_t a,
               double alpha) {
    const learning::LaplaceModel mNow(now, alpha);
    const learning::LaplaceModel mThen(then, alpha);
    double kl = 0;
    for (std::size_t s1 = 0; s1 < now.stateCount(); ++s1) {
        const double p = mNow.prob(s, a, s1);
        kl += p * std::log(p / mThen.prob(s, a, s1));
    }
    return kl;
}
} // namespace

TEST_CASE("divergence: exact against the dense definition, zero when nothing changed") {
    const std::size_t S = 30;
    learning::Experience e(S, 4);
    core::Rng rng(7);
    for (int i = 0; i < 300; ++i) {
        e.record(static_cast<std::size_t>(rng.below(30)),
                 static_cast<std::size_t>(rng.below(4)),
                 static_cast<std::size_t>(rng.below(30)),
                 0.0);
    }
    const learning::Experience then = e;
    learning::ModelDivergence d(S, 4);
    CHECK(d.divergence(e, 0.1) == 0.0);
    // Change two pairs: one seen before, one new.
    for (auto [s, a, s1] : {std::tuple{3u, 1u, 4u}, {3u, 1u, 29u}, {3u, 1u, 4u}, {11u, 2u, 0u}}) {
        const learning::JournalEntry entry{
            learning::JournalEntry::Kind::Transition, 0, 0, s, a, s1, 0.0};
        d.beforeApply(e, entry);
        e.record(s, a, s1, 0.0);
    }
    CHECK(d.changedPairs() == 2);
    for (double alpha : {0.1, 1.0 / S, 1.0}) {
        const double total = static_cast<double>(e.recordCount());
        const double expected = e.visits(3, 1) / total * denseKl(e, then, 3, 1, alpha) +
                                e.visits(11, 2) / total * denseKl(e, then, 11, 2, alpha);
        CAPTURE(alpha);
        CHECK(d.divergence(e, alpha) == doctest::Approx(expected).epsilon(1e-10));
        CHECK(d.divergence(e, alpha) > 0);
    }
    // alpha = 0 is smoothed with 1/S for the trigger: finite.
    CHECK(std::isfinite(d.divergence(e, 0.0)));
    d.reset();
    CHECK(d.changedPairs() == 0);
    CHECK(d.divergence(e, 0.1) == 0.0);
}

TEST_CASE("background solver: the worker's copy follows the journal and its policy matches") {
    core::GameConfig gc;
    gc.seed = 12;
    core::World w = core::makeWorld(gc);
    // The paper's solver (greedy, one-tick zone moves): the fast solver is checked against it.
    agent::AgentConfig legacy;
    legacy.policy = agent::PolicyKind::Greedy;
    legacy.zoneRecord = agent::RecordRule::Tick;
    agent::LearningNpc npc(legacy, w.arena, 12);
    control::Sidestepper player(3);
    npc.setMode(agent::Mode::Fsm);
    agent::play(w, player, npc, &npc, 2000);
    npc.computePolicy(w.tick);
    agent::BackgroundSolver solver(npc);
    agent::play(w, player, npc, &npc, 3000);
    REQUIRE(npc.zoneLevel().divergence() > 0);
    REQUIRE(solver.submit(true, w.tick));
    CHECK(npc.zoneLevel().changedPairs() == 0); // counted from the submitted model on
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!solver.install() && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    REQUIRE(npc.zoneLevel().solved()->tickAtSolve == w.tick);
    for (agent::MdpLevel* level : {&npc.zoneLevel(), npc.egoLevel()}) {
        const auto& got = *level->solved();
        // The worker replayed every observation: its visit counts are the game's (with the
        // ego level's rotation prior pooled in, as a foreground solve pools it).
        const learning::Experience counts = agent::withSymmetryPrior(
            level->experience(), level->shape(), npc.config().symmetryPrior);
        for (int s = 0; s < level->numStates(); ++s) {
            for (int a = 0; a < agent::kActions; ++a) {
                REQUIRE(got.visits(s, a) ==
                        doctest::Approx(counts.visits(static_cast<std::size_t>(s),
                                                      static_cast<std::size_t>(a))));
            }
        }
        // The fast solve agrees with the paper's Jacobi solve wherever the Q gap is clear.
        const agent::SolvedPolicy fast = got;
        level->solve(w.tick);
        const auto& ref = *level->solved();
        int clear = 0;
        for (int s = 0; s < level->numStates(); ++s) {
            auto row = ref.q.row(s);
            double best = row.maxCoeff();
            double second = -1e300;
            for (int a = 0; a < agent::kActions; ++a) {
                if (static_cast<std::size_t>(a) != ref.policy[static_cast<std::size_t>(s)]) {
                    second = std::max(second, row(a));
                }
            }
            if (best - second > 2 * ref.bound) {
                ++clear;
                CHECK(fast.policy[static_cast<std::size_t>(s)] ==
                      ref.policy[static_cast<std::size_t>(s)]);
            }
        }
        CHECK(clear >= 50); // unvisited states tie on every action; the visited ones count
    }
}

TEST_CASE(
    "background solver: its row-by-row model gives the policy a fresh model gives, bit for bit") {
    // The worker keeps one Laplace model per level and updates only the rows the journal
    // touched (new successors included; a decay rebuilds it). Each of its solves must equal
    // solveExperience on the game's own experience with a freshly built model and the same warm
    // start (the previous installed values): same V and Q to the last bit.
    for (const double halfLife : {0.0, 400.0}) {
        CAPTURE(halfLife);
        core::GameConfig gc;
        gc.seed = 5;
        core::World w = core::makeWorld(gc);
        agent::AgentConfig cfg;
        cfg.halfLife = halfLife;
        agent::LearningNpc npc(cfg, w.arena, 5);
        control::Kiter player(6);
        npc.setMode(agent::Mode::Fsm);
        agent::play(w, player, npc, &npc, 1500);
        npc.computePolicy(w.tick);
        agent::BackgroundSolver solver(npc);
        for (int round = 0; round < 6; ++round) {
            std::vector<Eigen::VectorXd> warm;
            for (agent::MdpLevel* level : {&npc.zoneLevel(), npc.egoLevel()}) {
                warm.push_back(level->solved()->values);
            }
            agent::play(w, player, npc, &npc, 300);
            REQUIRE(solver.submit(true, w.tick));
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
            while (!solver.install() && std::chrono::steady_clock::now() < deadline) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
            REQUIRE(npc.zoneLevel().solved()->tickAtSolve == w.tick);
            std::size_t i = 0;
            for (agent::MdpLevel* level : {&npc.zoneLevel(), npc.egoLevel()}) {
                const agent::SolvedPolicy ref = agent::solveExperience(
                    level->experience(),
                    level->humanActions(),
                    npc.config(),
                    true,
                    &warm[i++],
                    w.tick,
                    nullptr,
                    &level->shape(),
                    level->recordRule() == agent::RecordRule::Option ? &level->optionStats()
                                                                     : nullptr);
                const agent::SolvedPolicy& got = *level->solved();
                CHECK(got.sweeps == ref.sweeps);
                CHECK(got.values == ref.values);
                CHECK(got.q == ref.q);
                CHECK(got.policy == ref.policy);
            }
        }
        if (halfLife == 0.0) {
            CHECK(solver.incrementalModels() == 2 * 5); // both levels; the first solve builds
        } else {
            CHECK(solver.incrementalModels() == 0); // every tick decays: always rebuilt
        }
    }
}
