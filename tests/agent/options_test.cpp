/** @file The option zone level: trajectories cut into options by the executor's end rules, the
 *  semi-MDP's discounts, and the learning NPC's option executor and stochastic policy. */
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/mdp_level.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "support/board.hpp"

#include <array>
#include <cmath>
#include <doctest/doctest.h>
#include <memory>

using namespace dodge;
using core::Dir;

namespace {

struct Driver {
    core::World w;
    agent::AgentConfig cfg;
    std::unique_ptr<agent::MdpLevel> level;

    Driver(core::World world, int hold) : w(std::move(world)) {
        cfg.holdTicks = hold;
        level = std::make_unique<agent::MdpLevel>(
            std::make_unique<agent::PaperEncoder>(
                w.arena, 2, agent::PaperEncoder::Threat::Incoming),
            agent::RecordRule::Option,
            cfg);
    }
    /** One tick with the player moving `m` and the NPC standing; only the player observed. */
    int tick(Dir m) {
        const int s = level->encoder().encode(w, core::kPlayer);
        level->beginTick(w);
        core::step(w, {core::Command{m, Dir::None}, core::Command{}});
        level->endTick(w, {m, Dir::None}, {true, false});
        return s;
    }
    double visits(int s, int o) const {
        return level->experience().visits(static_cast<std::size_t>(s), static_cast<std::size_t>(o));
    }
};

} // namespace

TEST_CASE("option cutting: a zone change ends a go-d, holdTicks in the zone end a hold") {
    // 10 x 6 interior, G = 2: zone x = 0 for columns 0..4, 1 for 5..9.
    Driver d(
        test::worldFromAscii(
            {"..........", "...@......", "..........", "..........", "..........", ".........N"}),
        3);
    const int s0 = d.tick(Dir::E); // x 3 -> 4, same zone
    d.tick(Dir::E);                // x 4 -> 5: zone change east after 2 ticks
    CHECK(d.visits(s0, core::index(Dir::E)) == 1.0);
    CHECK(d.level->optionStats().executions(static_cast<std::size_t>(s0), 1, 2) == 1.0);
    CHECK(d.level->humanActions()(s0, core::index(Dir::E)) == 1.0);
    const int s1 = d.tick(Dir::None);
    d.tick(Dir::N); // moves inside the zone: still a hold
    d.tick(Dir::None);
    CHECK(d.visits(s1, agent::kHold) == 1.0);
    CHECK(d.level->optionStats().executions(static_cast<std::size_t>(s1), agent::kHold, 3) == 1.0);
    CHECK(d.level->experience().recordCount() == 2);
    // The discounted reward is the per-tick rewards' discounted sum (not the segment mean).
    const auto& st = d.level->optionStats();
    const double r0 = st.rewardAt(static_cast<std::size_t>(s1), agent::kHold, 0);
    const double r1 = st.rewardAt(static_cast<std::size_t>(s1), agent::kHold, 1);
    const double r2 = st.rewardAt(static_cast<std::size_t>(s1), agent::kHold, 2);
    CHECK(st.discountedReward(static_cast<std::size_t>(s1), agent::kHold, 0.9) ==
          doctest::Approx(r0 + 0.9 * r1 + 0.81 * r2));
}

TEST_CASE("option cutting: an incoming ball starts a takeover, recorded as the threatened "
          "state's one option") {
    test::BoardOptions opts;
    opts.ballOwner = core::kNpc;
    Driver d(
        test::worldFromAscii(
            {"..........", ".@.......<", "..........", "..........", "..........", ".........N"},
            opts),
        8);
    const int s0 = d.level->encoder().encode(d.w, core::kPlayer);
    const auto& enc = static_cast<const agent::PaperEncoder&>(d.level->encoder());
    REQUIRE(enc.decode(s0).threat); // 8 cells away on its line at 2 cells per tick: incoming
    d.tick(Dir::N);                 // dodge off the line: the ball is no longer a threat
    int guard = 0;
    while (d.level->experience().recordCount() == 0 && guard++ < 8) {
        d.tick(Dir::None);
    }
    CHECK(d.visits(s0, agent::kHold) == 1.0);
    for (int o = 0; o < agent::kHold; ++o) {
        CHECK(d.visits(s0, o) == 0.0);
    }
    // In a threatened state the shape allows the takeover only.
    const agent::LevelShape& sh = d.level->shape();
    CHECK(sh.role[static_cast<std::size_t>(s0)] == agent::LevelShape::Forced);
}

TEST_CASE("option level: never a blocked move, and the semi-MDP's Laplace prior has a duration") {
    core::GameConfig gc;
    gc.seed = 3;
    core::World w = core::makeWorld(gc);
    agent::AgentConfig cfg; // ego: option zone level, soft policy
    REQUIRE(cfg.zoneOptions());
    agent::LearningNpc npc(cfg, w.arena, 3);
    control::Kiter player(4);
    npc.setMode(agent::Mode::Fsm);
    agent::play(w, player, npc, &npc, 4000);
    npc.computePolicy(w.tick);
    const agent::MdpLevel& zone = npc.zoneLevel();
    REQUIRE(zone.solved());
    const auto& spec = zone.solved()->spec;
    const auto& sh = zone.shape();
    for (int s = 0; s < zone.numStates(); ++s) {
        for (int a = 0; a < zone.numActions(); ++a) {
            if (spec.allowed(s, a) > 0) {
                CHECK(sh.feasible[static_cast<std::size_t>(s * zone.numActions() + a)] == 1);
                CHECK(zone.experience().visits(static_cast<std::size_t>(s),
                                               static_cast<std::size_t>(a)) > 0);
            }
        }
    }
    // An untried option is discounted like the option's executions elsewhere, not by gamma^1.
    const learning::StateActionMatrix g =
        agent::levelDiscounts(zone.experience(), &zone.optionStats(), cfg.gamma, zone.alpha());
    const double holdMean = zone.optionStats().meanDiscount(agent::kHold, cfg.gamma, -1);
    REQUIRE(holdMean > 0);
    CHECK(holdMean < std::pow(cfg.gamma, 2));
    int untried = -1;
    for (int s = 0; s < zone.numStates() && untried < 0; ++s) {
        if (zone.experience().visits(static_cast<std::size_t>(s), agent::kHold) == 0) {
            untried = s;
        }
    }
    REQUIRE(untried >= 0);
    CHECK(g(untried, agent::kHold) == doctest::Approx(holdMean));
}

TEST_CASE("soft policy: the NPC's choices follow the acting distribution's frequencies") {
    core::GameConfig gc;
    gc.seed = 8;
    core::World w = core::makeWorld(gc);
    agent::AgentConfig cfg;
    agent::LearningNpc npc(cfg, w.arena, 8);
    control::Sidestepper player(9);
    npc.setMode(agent::Mode::Fsm);
    agent::play(w, player, npc, &npc, 6000);
    npc.computePolicy(w.tick);
    const agent::MdpLevel& zone = npc.zoneLevel();
    // The most visited deciding state with a mixed distribution: sample it many times.
    int best = -1;
    double bestVisits = 0;
    for (int s = 0; s < zone.numStates(); ++s) {
        const auto p = zone.actionDistribution(s);
        const double top = *std::max_element(p.begin(), p.end());
        if (top > 0 && top < 0.9 && zone.stateVisits(s) > bestVisits) {
            best = s;
            bestVisits = zone.stateVisits(s);
        }
    }
    REQUIRE(best >= 0);
    const auto p = zone.actionDistribution(best);
    core::Rng rng(5);
    std::array<int, agent::kOptionActions> n{};
    const int draws = 20000;
    for (int i = 0; i < draws; ++i) {
        const int a = zone.chooseAction(best, true, rng);
        REQUIRE(a >= 0);
        ++n[static_cast<std::size_t>(a)];
    }
    for (std::size_t a = 0; a < n.size(); ++a) {
        CAPTURE(a);
        const double sd = std::sqrt(p[a] * (1 - p[a]) / draws);
        CHECK(std::abs(n[a] / static_cast<double>(draws) - p[a]) <= 4 * sd + 1e-12);
    }
}

TEST_CASE("FadingCounts: a decay is O(1) (a scale), values are the faded counts") {
    agent::FadingCounts c(3, 4);
    c.add(1, 2, 1.0);
    for (int i = 0; i < 10; ++i) {
        c.decay(0.5);
    }
    c.add(1, 2, 1.0);
    CHECK(c(1, 2) == doctest::Approx(1.0 + std::pow(0.5, 10)));
    CHECK(c.values()(1, 2) == doctest::Approx(1.0 + std::pow(0.5, 10)));
    for (int i = 0; i < 40; ++i) {
        c.decay(1e-5); // crosses the renormalisation threshold
    }
    c.add(0, 0, 2.0);
    CHECK(c(0, 0) == doctest::Approx(2.0));
    CHECK(c(1, 2) >= 0.0);
    CHECK(c(1, 2) < 1e-150);
    c.clear();
    CHECK(c.values().sum() == 0.0);
}
