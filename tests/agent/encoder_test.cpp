// State encoders: round trips over every state, symmetry of "self", rewards that tell a hit
// from a dodge, and the zone decomposition.
#include "dodge/agent/ego_encoder.hpp"
#include "dodge/agent/mdp_level.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/agent/zones.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/fsm_controller.hpp"
#include "dodge/core/query.hpp"

#include <array>
#include <cmath>
#include <doctest/doctest.h>
#include <set>
#include <utility>

using namespace dodge;

namespace {
core::World openWorld(int w = 25, int h = 15) {
    core::GameConfig c;
    c.width = w;
    c.height = h;
    c.obstacles = 0;
    return core::makeWorld(c);
}
} // namespace

TEST_CASE("zones: every cell in exactly one zone, zones differ by at most one cell") {
    for (auto [w, h, G] : {std::tuple{25, 15, 5}, {25, 15, 2}, {40, 30, 12}, {9, 7, 7}}) {
        const core::Arena arena(w, h);
        const agent::ZoneGrid zones(arena, G);
        std::vector<int> size(static_cast<std::size_t>(zones.count()), 0);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const int z = zones.zoneOf({x, y});
                REQUIRE(z >= 0);
                REQUIRE(z < zones.count());
                ++size[static_cast<std::size_t>(z)];
            }
        }
        const auto [lo, hi] = std::minmax_element(size.begin(), size.end());
        CHECK(*lo > 0);
        // Rows and columns split evenly, so zone areas differ by at most one row and column.
        CHECK(*hi - *lo <= (w / G + 1) + (h / G + 1) + 1);
        for (int z = 0; z < zones.count(); ++z) {
            CHECK(zones.zoneOf(zones.target(z)) == z);
        }
    }
}

TEST_CASE("zones: G out of range is refused with the allowed range") {
    const core::Arena arena(25, 15);
    CHECK_THROWS_WITH_AS(
        agent::ZoneGrid(arena, 1), doctest::Contains("[2, 15]"), std::invalid_argument);
    CHECK_THROWS_AS(agent::ZoneGrid(arena, 16), std::invalid_argument);
    CHECK_NOTHROW(agent::ZoneGrid(arena, 15));
}

TEST_CASE("paper encoder: |S| = 2 G^4 and every state round-trips") {
    for (int G : {2, 3, 5, 7}) {
        const core::Arena arena(25, 15);
        const agent::PaperEncoder enc(arena, G);
        CHECK(enc.numStates() == 2 * G * G * G * G);
        for (int s = 0; s < enc.numStates(); ++s) {
            const auto f = enc.decode(s);
            REQUIRE(enc.compose(f) == s);
            CHECK(f.selfZone < G * G);
            CHECK(f.opponentZone < G * G);
        }
    }
}

TEST_CASE("ego encoder: every state round-trips, with and without opponent features") {
    for (bool opp : {false, true}) {
        const agent::EgoEncoder enc(opp);
        CHECK(enc.numStates() == (opp ? 14208 : 1184));
        std::set<std::string> descriptions;
        for (int s = 0; s < enc.numStates(); ++s) {
            const auto f = enc.decode(s);
            REQUIRE(enc.compose(f) == s);
            descriptions.insert(enc.describe(s));
        }
        CHECK(descriptions.size() == static_cast<std::size_t>(enc.numStates()));
    }
}

TEST_CASE("encoders are the same function for either self (role swap)") {
    core::World w = openWorld();
    w.chars[0].pos = {5, 7};
    w.chars[1].pos = {15, 7};
    w.balls.push_back(core::Ball{{11, 7}, core::Dir::W, core::kNpc, 0, 10}); // at the player
    core::World swapped = w;
    std::swap(swapped.chars[0], swapped.chars[1]);
    swapped.balls[0].owner = core::kPlayer;
    const agent::EgoEncoder ego(true);
    const agent::PaperEncoder paper(w.arena, 5);
    CHECK(ego.encode(w, core::kPlayer) == ego.encode(swapped, core::kNpc));
    CHECK(ego.encode(w, core::kNpc) == ego.encode(swapped, core::kPlayer));
    CHECK(paper.encode(w, core::kPlayer) == paper.encode(swapped, core::kNpc));
    const auto f = ego.features(w, core::kPlayer);
    CHECK(f.ball >= 2);
    CHECK(f.ballDir == core::Dir::W);
    CHECK(f.offset == 0);
    CHECK(f.eta == 3);                            // 6 cells at 2 cells per tick
    CHECK(ego.features(w, core::kNpc).ball == 0); // its own ball is no threat to the NPC
}

TEST_CASE("ego encoder: walls bits and the hit value") {
    core::World w = openWorld();
    w.chars[1].pos = {0, 0};
    w.chars[0].pos = {1, 0}; // the opponent blocks the east move
    const agent::EgoEncoder ego;
    const auto f = ego.features(w, core::kNpc);
    CHECK(f.walls == ((1 << 0) | (1 << 1) | (1 << 3))); // N, E (opponent), W
    w.chars[1].hit = true;
    CHECK(ego.features(w, core::kNpc).ball == 1);
}

TEST_CASE("a hit is penalised more than a dodge, in the reward and in the learned R(s,a)") {
    // NPC at (10,7); a player ball 2 cells east flying west. Stepping north dodges; standing is
    // hit.
    auto scenario = [] {
        core::World w = openWorld();
        w.chars[0].pos = {20, 2};
        w.chars[1].pos = {10, 7};
        w.balls.push_back(core::Ball{{12, 7}, core::Dir::W, core::kPlayer, 0, 2});
        return w;
    };
    agent::AgentConfig cfg;
    for (int kind = 0; kind < 2; ++kind) {
        core::World probe = scenario();
        std::unique_ptr<agent::StateEncoder> enc;
        if (kind == 0) {
            enc = std::make_unique<agent::EgoEncoder>();
        } else {
            enc = std::make_unique<agent::PaperEncoder>(probe.arena, 5);
        }
        CAPTURE(enc->name());
        agent::MdpLevel level(std::move(enc), agent::RecordRule::Tick, cfg);
        double rewardDodge = 0;
        double rewardHit = 0;
        for (core::Dir move : {core::Dir::N, core::Dir::E}) {
            core::World w = scenario();
            level.beginTick(w);
            const auto ev = core::step(w, {core::Command{}, core::Command{move, core::Dir::None}});
            (move == core::Dir::N ? rewardDodge : rewardHit) =
                level.encoder().reward(w, core::kNpc, cfg.rewards);
            CHECK(ev.hitsTaken[1] == (move == core::Dir::E ? 1 : 0));
            level.endTick(w, {core::Dir::None, move}, {false, true});
        }
        CHECK(rewardHit < rewardDodge - 5.0);
        const int s = level.encoder().encode(scenario(), core::kNpc);
        const auto R = level.solverRewards();
        CHECK(R(s, core::index(core::Dir::E)) < R(s, core::index(core::Dir::N)) - 5.0);
    }
}

TEST_CASE("encodeWithReward: encode()'s state and the documented reward, on a played stream") {
    // An FSM against the sidestepper, 20 000 ticks with obstacles and flying balls: every world of
    // the stream, both selves, every encoder. The state must be encode()'s; the reward must be
    // the formula of RewardWeights, written out here independently (ego: a ball on my line coming
    // at me within the state's window; paper: an opponent ball in my zone, distance in zones,
    // a throwing chance).
    core::GameConfig c;
    core::World w = core::makeWorld(c);
    control::FsmController fsm(3);
    control::Sidestepper player(4);
    const agent::RewardWeights weights;
    const agent::PaperEncoder paper(w.arena, 5);
    const agent::PaperEncoder paper7(w.arena, 7);
    const agent::EgoEncoder ego(false);
    const agent::EgoEncoder egoOpp(true);
    auto closeness = [](double d, double safe) {
        return std::max(0.0, 1.0 - std::abs(d - safe) / safe);
    };
    auto egoReward = [&](const agent::EgoEncoder& e, int self) {
        const auto& me = w.chars[static_cast<std::size_t>(self)];
        const auto& them = w.chars[static_cast<std::size_t>(core::other(self))];
        const core::Threat t = core::nearestThreat(
            w, self, agent::EgoEncoder::kEtaBuckets * std::max(1, w.config.ballSpeed), 1);
        double r = me.hit ? -weights.hit : (t.found && t.offset == 0 ? -weights.near : 0.0);
        if (e.withOpponent()) {
            r += weights.distance * closeness(core::manhattan(me.pos, them.pos), weights.safeCells);
        }
        return r;
    };
    auto paperReward = [&](const agent::PaperEncoder& e, int self) {
        const auto& z = e.zones();
        const auto& me = w.chars[static_cast<std::size_t>(self)];
        const auto& them = w.chars[static_cast<std::size_t>(core::other(self))];
        const double d = z.zoneDistance(z.zoneOf(me.pos), z.zoneOf(them.pos));
        bool ballInZone = false;
        for (const core::Ball& b : w.balls) {
            ballInZone = ballInZone || (b.owner != self && z.zoneOf(b.pos) == z.zoneOf(me.pos));
        }
        // A throwing chance: a ball ready (cooldown 0, fewer than the limit in flight) and the
        // opponent on my row or column within the throw range, nothing in between.
        int mine = 0;
        for (const core::Ball& b : w.balls) {
            mine += b.owner == self ? 1 : 0;
        }
        const bool sameLine = me.pos.x == them.pos.x || me.pos.y == them.pos.y;
        const bool chance = me.cooldown == 0 &&
                            mine < std::min(w.config.maxBallsPerSide, core::kMaxBallsPerSide) &&
                            sameLine && core::manhattan(me.pos, them.pos) <= weights.throwRange &&
                            core::clearLine(w.arena, me.pos, them.pos);
        return weights.distance * closeness(d, weights.safeZones) -
               (ballInZone ? weights.near : 0.0) - (me.hit ? weights.hit : 0.0) +
               (chance ? weights.line : 0.0);
    };
    int stateMismatches = 0;
    int rewardMismatches = 0;
    int hits = 0;
    int threatened = 0;
    int penalised = 0;
    int chances = 0;
    for (int t = 0; t < 20000; ++t) {
        if (w.matchOver) {
            core::startNextMatch(w);
        }
        const auto ev = core::step(w, {player.decide(w, core::kPlayer), fsm.decide(w, core::kNpc)});
        hits += ev.hitsTaken[0] + ev.hitsTaken[1];
        for (int self = 0; self < 2; ++self) {
            chances += core::throwingChance(w, self, weights.throwRange) ? 1 : 0;
            const std::array<std::pair<const agent::StateEncoder*, double>, 4> cases{
                std::pair{&paper, paperReward(paper, self)},
                std::pair{&paper7, paperReward(paper7, self)},
                std::pair{&ego, egoReward(ego, self)},
                std::pair{&egoOpp, egoReward(egoOpp, self)}};
            for (const auto& [e, expected] : cases) {
                double r = -12345;
                const int s = e->encodeWithReward(w, self, weights, r);
                threatened += e->threatened(s) ? 1 : 0;
                penalised += r < 0 ? 1 : 0;
                stateMismatches += s != e->encode(w, self) ? 1 : 0;
                rewardMismatches += std::abs(r - expected) > 1e-12 ? 1 : 0;
                rewardMismatches += e->reward(w, self, weights) != r ? 1 : 0;
            }
        }
    }
    CHECK(stateMismatches == 0);
    CHECK(rewardMismatches == 0);
    CHECK(chances > 1000);    // the line bonus is exercised ...
    CHECK(hits > 20);         // the stream has hits ...
    CHECK(threatened > 1000); // ... threatened states ...
    CHECK(penalised > 1000);  // ... and penalties, so every reward branch ran
}

TEST_CASE("MdpLevel re-encodes when the world changed between endTick and the next beginTick") {
    // endTick's states are reused by the next beginTick only for the same, unchanged world.
    agent::AgentConfig cfg;
    for (bool teleport : {false, true}) {
        CAPTURE(teleport);
        core::World w = openWorld();
        w.chars[0].pos = {20, 2};
        w.chars[1].pos = {10, 7};
        agent::MdpLevel level(
            std::make_unique<agent::PaperEncoder>(w.arena, 5), agent::RecordRule::Tick, cfg);
        const std::array<bool, 2> npcOnly{false, true};
        const core::Command north{core::Dir::N, core::Dir::None};
        level.beginTick(w);
        core::step(w, {core::Command{}, north});
        level.endTick(w, {core::Dir::None, core::Dir::N}, npcOnly);
        if (teleport) {
            w.chars[1].pos = {2, 13}; // another zone: a test, an editor or a replay moved it
        }
        const int s0 = level.encoder().encode(w, core::kNpc);
        level.beginTick(w);
        core::step(w, {core::Command{}, north});
        level.endTick(w, {core::Dir::None, core::Dir::N}, npcOnly);
        const int s1 = level.encoder().encode(w, core::kNpc);
        CHECK(level.experience().count(static_cast<std::size_t>(s0),
                                       core::index(core::Dir::N),
                                       static_cast<std::size_t>(s1)) >= 1.0);
        CHECK(level.experience().recordCount() == 2);
    }
}
