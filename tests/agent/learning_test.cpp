// The learning claims, tested statistically with fixed seeds: after watching a dodging
// demonstrator, the learned NPC (default ego state) is hit far less often per ball than a random
// walker, also when it learned only from the human's role-swapped moves; the modes behave as
// documented; the paper's state is measured and reported, not asserted to learn.
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/simple_controllers.hpp"

#include <cmath>
#include <doctest/doctest.h>
#include <numeric>
#include <set>

using namespace dodge;

namespace {

constexpr std::int64_t kTrain = 20000;
constexpr std::int64_t kEval = 10000;
constexpr int kSeeds = 5;

struct EvalResult {
    double hitRate = 0;  ///< NPC hits per ball the demonstrator threw
    double coverage = 0; ///< distinct cells the NPC visited / free cells
};

/** Train a learner against the sidestepper, then evaluate `mode` (or a random NPC). */
EvalResult trainAndEval(std::uint64_t seed,
                        agent::AgentConfig cfg,
                        std::optional<agent::Mode> mode,
                        std::int64_t trainTicks = kTrain) {
    core::GameConfig gc;
    gc.seed = seed;
    core::World w = core::makeWorld(gc);
    agent::LearningNpc npc(cfg, w.arena, seed);
    control::Sidestepper player(core::deriveSeed(seed, 1));
    npc.setMode(agent::Mode::Fsm);
    agent::play(w, player, npc, &npc, trainTicks);
    npc.computePolicy(w.tick);
    std::set<int> cells;
    const agent::TickObserver visit = [&](const core::World& wd, const auto&, const auto&) {
        cells.insert(wd.arena.cellIndex(wd.chars[1].pos));
    };
    agent::PlayStats st;
    if (mode) {
        npc.setMode(*mode);
        st = agent::play(w, player, npc, &npc, kEval, visit);
    } else {
        control::RandomController random(core::deriveSeed(seed, 2));
        st = agent::play(w, player, random, nullptr, kEval, visit);
    }
    return {st.npcHitRate(), static_cast<double>(cells.size()) / w.arena.freeCount()};
}

struct Sample {
    double mean = 0;
    double var = 0;
    int n = 0;
};
Sample summarise(const std::vector<double>& v) {
    Sample s;
    s.n = static_cast<int>(v.size());
    s.mean = std::accumulate(v.begin(), v.end(), 0.0) / s.n;
    for (double x : v) {
        s.var += (x - s.mean) * (x - s.mean) / (s.n - 1);
    }
    return s;
}
/** Welch's t statistic of a - b. */
double welch(const Sample& a, const Sample& b) {
    return (a.mean - b.mean) / std::sqrt(a.var / a.n + b.var / b.n + 1e-300);
}

std::vector<double> hitRates(agent::AgentConfig cfg, std::optional<agent::Mode> mode) {
    std::vector<double> v;
    for (int seed = 1; seed <= kSeeds; ++seed) {
        v.push_back(trainAndEval(static_cast<std::uint64_t>(seed), cfg, mode).hitRate);
    }
    return v;
}

} // namespace

// Measured (5 seeds, 20 000 training + 10 000 evaluation ticks, sidestepper, default rules; the
// MESSAGE lines print them; the figures of the last run are in docs/LEARNING.md, their one
// place). The assertions leave wide margins: the
// target of the learning issue (<= 0.03 in the best mode), and Welch t < -8 against random (with 5
// + 5 seeds, |t| > 4.6 is already p < 0.002).
TEST_CASE("learning: the ego NPC learns to dodge far better than random (statistical)" *
          doctest::test_suite("slow")) {
    const agent::AgentConfig cfg; // defaults: ego state, both sources
    const Sample random = summarise(hitRates(cfg, std::nullopt));
    const Sample mdp = summarise(hitRates(cfg, agent::Mode::Mdp));
    const Sample hybrid = summarise(hitRates(cfg, agent::Mode::Hybrid));
    MESSAGE("hits per ball: random " << random.mean << ", ego mdp " << mdp.mean << ", ego hybrid "
                                     << hybrid.mean);
    CHECK(random.mean > 0.25);
    CHECK(mdp.mean <= 0.03);
    CHECK(hybrid.mean < 0.06);
    CHECK(welch(mdp, random) < -8.0);
    CHECK(welch(hybrid, random) < -8.0);
    CHECK(mdp.mean * 10 < random.mean);
}

TEST_CASE("learning: dodging is learned purely by watching the human (role-swapped only)" *
          doctest::test_suite("slow")) {
    agent::AgentConfig cfg;
    cfg.source = agent::Source::Human;
    const Sample random = summarise(hitRates(cfg, std::nullopt));
    const Sample mdp = summarise(hitRates(cfg, agent::Mode::Mdp));
    MESSAGE("human-only ego mdp " << mdp.mean << " vs random " << random.mean);
    // Higher than learning from both sides (docs/LEARNING.md) since the poised-opponent states
    // (format 1.3): the NPC's own close-range situations are seen only through the player's, so it
    // falls back to the FSM there more often. The claim is "far below random" (0.43); 0.12 leaves a
    // margin.
    CHECK(mdp.mean < 0.12);
    CHECK(welch(mdp, random) < -8.0);
}

TEST_CASE("learning: the learned NPC keeps moving about the arena (no camping)") {
    const agent::AgentConfig cfg;
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        const EvalResult r = trainAndEval(seed, cfg, agent::Mode::Mdp);
        CAPTURE(seed);
        CHECK(r.coverage > 0.3);
    }
}

TEST_CASE("learning: an untrained table does not dodge (it is learning that helps)") {
    agent::AgentConfig cfg;
    cfg.fallback = false; // a zero-observation policy, taken literally
    std::vector<double> untrained;
    for (int seed = 1; seed <= kSeeds; ++seed) {
        untrained.push_back(
            trainAndEval(static_cast<std::uint64_t>(seed), cfg, agent::Mode::Mdp, 0).hitRate);
    }
    const Sample u = summarise(untrained);
    MESSAGE("untrained ego mdp " << u.mean);
    CHECK(u.mean > 0.1);
}

// Measured in the same runs as above (docs/LEARNING.md). Asserted with wide margins: the paper's
// state dodges better than a random walker (Welch t well below -3), and the egocentric state is hit
// at least five times less than the paper's.
TEST_CASE("learning: the paper's state beats random and the ego state beats it far" *
          doctest::test_suite("slow")) {
    agent::AgentConfig cfg;
    cfg.state = agent::StateKind::Paper;
    agent::AgentConfig pure = cfg;
    pure.fallback = false;
    pure.alpha = 1.0;
    const Sample random = summarise(hitRates(cfg, std::nullopt));
    const Sample mdp = summarise(hitRates(cfg, agent::Mode::Mdp));
    const Sample hybrid = summarise(hitRates(cfg, agent::Mode::Hybrid));
    const Sample pureMdp = summarise(hitRates(pure, agent::Mode::Mdp));
    const Sample ego = summarise(hitRates(agent::AgentConfig{}, agent::Mode::Mdp));
    MESSAGE("paper state, hits per ball: random "
            << random.mean << ", mdp " << mdp.mean << " (t " << welch(mdp, random) << "), hybrid "
            << hybrid.mean << " (t " << welch(hybrid, random)
            << "), pure paper (alpha 1, no fallback) mdp " << pureMdp.mean << "; ego mdp "
            << ego.mean);
    CHECK(welch(mdp, random) < -3.0);
    CHECK(welch(hybrid, random) < -3.0);
    CHECK(mdp.mean < 0.75 * random.mean);
    CHECK(ego.mean * 5 < mdp.mean);
    CHECK(pureMdp.mean > mdp.mean); // the paper's prior and no fallback: worse than ours
}

TEST_CASE("modes: no policy is used before one is computed") {
    core::GameConfig gc;
    core::World w = core::makeWorld(gc);
    agent::LearningNpc npc(agent::AgentConfig{}, w.arena, 1);
    npc.setMode(agent::Mode::Mdp);
    CHECK_FALSE(npc.hasPolicy());
    CHECK(npc.effectiveMode() == agent::Mode::Fsm);
    control::IdleController idle;
    agent::play(w, idle, npc, &npc, 50);
    CHECK(npc.policyMoves() == 0);
    npc.computePolicy(w.tick);
    CHECK(npc.hasPolicy());
    CHECK(npc.effectiveMode() == agent::Mode::Mdp);
}

TEST_CASE("modes: hybrid lets the MDP steer about mdpShare of the ticks") {
    core::GameConfig gc;
    core::World w = core::makeWorld(gc);
    agent::AgentConfig cfg;
    cfg.state = agent::StateKind::Paper;
    cfg.confidence = 0;
    agent::LearningNpc npc(cfg, w.arena, 3);
    control::Sidestepper player(9);
    npc.setMode(agent::Mode::Fsm);
    agent::play(w, player, npc, &npc, 5000);
    npc.computePolicy(w.tick);
    npc.mutableConfig().fallback = false;
    npc.setMode(agent::Mode::Hybrid);
    agent::play(w, player, npc, &npc, 4000);
    const double share = static_cast<double>(npc.policyMoves()) / 4000.0;
    CHECK(share == doctest::Approx(0.9).epsilon(0.03));
}

TEST_CASE("modes: mdp-fsm gives the FSM a goal in a neighbouring zone") {
    core::GameConfig gc;
    core::World w = core::makeWorld(gc);
    agent::AgentConfig cfg;
    cfg.fallback = false;
    agent::LearningNpc npc(cfg, w.arena, 4);
    control::Sidestepper player(5);
    npc.setMode(agent::Mode::Fsm);
    agent::play(w, player, npc, &npc, 3000);
    npc.computePolicy(w.tick);
    npc.setMode(agent::Mode::MdpFsm);
    const auto& zones = npc.zoneEncoder().zones();
    int checked = 0;
    const agent::TickObserver check = [&](const core::World&, const auto&, const auto&) {
        if (npc.goalZone() >= 0 && npc.fsm().goal()) {
            CHECK(zones.zoneOf(*npc.fsm().goal()) == npc.goalZone());
            ++checked;
        }
    };
    agent::play(w, player, npc, &npc, 500, check);
    CHECK(checked > 400);
}
