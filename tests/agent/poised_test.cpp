/** @file The opponent poised to throw: a threat before any ball flies (core::poisedOpponent), the
 *  ego state's values for it, the takeover condition both levels share, and the option
 *  executor keeping a throwing line while its chance matures. */
#include "dodge/agent/ego_encoder.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/query.hpp"
#include "support/board.hpp"

#include <doctest/doctest.h>
#include <memory>

using namespace dodge;
using core::Dir;

namespace {

/** Player and NPC on one row of an open 12 x 5 board, the player `gap` cells west of the NPC. */
core::World row(int gap, const std::string& between = "") {
    std::string line(12, '.');
    line[1] = '@';
    line[static_cast<std::size_t>(1 + gap)] = 'N';
    for (std::size_t i = 0; i < between.size(); ++i) {
        line[2 + i] = between[i];
    }
    return test::worldFromAscii(
        {"............", "............", line, "............", "............"});
}

/** An open board of the default arena's size (25 x 15) with the player and the NPC on the given
 *  cells. */
core::World openBoard(core::Vec2 player, core::Vec2 npc) {
    std::vector<std::string> rows(15, std::string(25, '.'));
    rows[static_cast<std::size_t>(player.y)][static_cast<std::size_t>(player.x)] = '@';
    rows[static_cast<std::size_t>(npc.y)][static_cast<std::size_t>(npc.x)] = 'N';
    return test::worldFromAscii(std::vector<std::string_view>(rows.begin(), rows.end()));
}

/** The engagement tests' configuration: no difficulty, no FSM fallback, the engagement rule
 *  after one calm tick. */
agent::AgentConfig engagingConfig() {
    agent::AgentConfig cfg;
    cfg.mistakes = 0;
    cfg.fallback = false;
    cfg.engageTicks = 1;
    return cfg;
}

/** An NPC in mdp mode with a policy from no data, so that the rules under test move it. */
std::unique_ptr<agent::LearningNpc>
engagingNpc(const agent::AgentConfig& cfg, const core::World& w, std::uint64_t seed) {
    auto npc = std::make_unique<agent::LearningNpc>(cfg, w.arena, seed);
    npc->computePolicy(0);
    npc->setMode(agent::Mode::Mdp);
    return npc;
}

} // namespace

TEST_CASE("poised opponent: in line, near, a ball ready, described as the ball it could throw") {
    core::World w = row(2); // speed 2: window 4 cells
    core::Threat p = core::poisedOpponent(w, core::kNpc, 4);
    REQUIRE(p.found);
    CHECK(p.dir == Dir::E); // its ball would fly east, at the NPC
    CHECK(p.along == 2);
    CHECK(p.offset == 0);
    CHECK(p.eta == 1);
    CHECK(core::poisedOpponent(row(4), core::kNpc, 4).eta == 2);
    CHECK_FALSE(core::poisedOpponent(row(5), core::kNpc, 4).found); // beyond the window

    w.chars[core::kPlayer].cooldown = 1; // throws next tick: still poised
    CHECK(core::poisedOpponent(w, core::kNpc, 4).found);
    w.chars[core::kPlayer].cooldown = 2; // no throw for two ticks
    CHECK_FALSE(core::poisedOpponent(w, core::kNpc, 4).found);

    CHECK_FALSE(core::poisedOpponent(row(3, "#"), core::kNpc, 4).found); // no clear line

    // On the row beside: offset +-1, as for a ball (its line minus self's).
    core::World beside = test::worldFromAscii(
        {"............", ".@..........", "...N........", "............", "............"});
    p = core::poisedOpponent(beside, core::kNpc, 4);
    REQUIRE(p.found);
    CHECK(p.dir == Dir::E);
    CHECK(p.offset == -1);
    // Two rows away: not poised (a throw would need a step onto the line and a turn).
    core::World twoRows = test::worldFromAscii(
        {".@..........", "............", "...N........", "............", "............"});
    CHECK_FALSE(core::poisedOpponent(twoRows, core::kNpc, 4).found);
}

TEST_CASE("poised opponent: not while all its balls fly") {
    test::BoardOptions o;
    o.config.maxBallsPerSide = 1;
    o.ballOwner = core::kPlayer;
    // The player's one ball flies north, away from the NPC.
    core::World w = test::worldFromAscii(
        {"....^.......", "............", ".@.N........", "............", "............"}, o);
    CHECK_FALSE(core::poisedOpponent(w, core::kNpc, 4).found);
    w.balls.clear();
    CHECK(core::poisedOpponent(w, core::kNpc, 4).found);
}

TEST_CASE("ego state: the poised values round-trip, take over, and cost nothing by themselves") {
    const agent::EgoEncoder ego;
    CHECK(agent::EgoEncoder::kBallValues == agent::EgoEncoder::kFlyingValues + 24);
    core::World w = row(2);
    const agent::EgoEncoder::Features f = ego.features(w, core::kNpc);
    CHECK(f.poised);
    CHECK(f.ball >= 2);
    const int s = ego.compose(f);
    CHECK(s >= agent::EgoEncoder::kFlyingValues * 16); // after every pre-1.3 state
    CHECK(ego.decode(s).poised);
    CHECK(ego.compose(ego.decode(s)) == s);
    CHECK(ego.threatened(s));
    CHECK(agent::EgoEncoder::takeover(w, core::kNpc));
    agent::RewardWeights rw;
    double r = 1;
    ego.encodeWithReward(w, core::kNpc, rw, r);
    CHECK(r == 0.0); // only a ball on the line (near) or a hit costs

    // A ball coming wins over the poised opponent: it is the sooner danger.
    test::BoardOptions o;
    o.ballOwner = core::kPlayer;
    core::World both = test::worldFromAscii(
        {"............", ".@.N........", "...v........", "............", "............"}, o);
    both.balls[0].dir = Dir::N; // flying at the NPC from the south
    const agent::EgoEncoder::Features g = ego.features(both, core::kNpc);
    CHECK_FALSE(g.poised);
    CHECK(g.ballDir == Dir::N);
}

TEST_CASE("takeover: the zone level's threat bit is the ego level's condition, tick by tick") {
    core::GameConfig game;
    game.seed = 7;
    core::World w = core::makeWorld(game);
    const agent::EgoEncoder ego;
    const agent::PaperEncoder zone(w.arena, 5, agent::PaperEncoder::Threat::Incoming);
    control::RandomController a(11);
    control::RandomController b(12);
    int threatened = 0;
    int poised = 0;
    for (int t = 0; t < 4000; ++t) {
        for (int self : {core::kPlayer, core::kNpc}) {
            const bool egoSays = ego.threatened(ego.encode(w, self));
            CHECK(zone.decode(zone.encode(w, self)).threat == egoSays);
            threatened += egoSays ? 1 : 0;
            poised += ego.features(w, self).poised ? 1 : 0;
        }
        if (w.matchOver) {
            core::startNextMatch(w);
        }
        core::step(w, {a.decide(w, core::kPlayer), b.decide(w, core::kNpc)});
    }
    CHECK(poised > 0);
    CHECK(threatened > poised);
}

TEST_CASE("option executor: a throwing chance keeps the line until the throw") {
    agent::AgentConfig cfg; // ego, option zone level
    cfg.mistakes = 0;
    core::World w = row(8); // in line, beyond the poised window, within throw range
    agent::LearningNpc npc(cfg, w.arena, 5);
    npc.computePolicy(0);
    npc.setMode(agent::Mode::Mdp);
    REQUIRE(npc.hasPolicy());
    w.chars[core::kNpc].facing = Dir::N; // not facing the player yet
    const core::Command first = npc.decide(w, core::kNpc);
    CHECK(first.move == Dir::W); // the turn that keeps the line: a step towards the player
    core::step(w, {core::Command{}, first});
    int thrownAt = -1;
    for (int t = 1; t <= 8 && thrownAt < 0; ++t) {
        const core::Command c = npc.decide(w, core::kNpc);
        CAPTURE(t);
        CHECK(c.move == Dir::None); // facing the player: stand on the line
        if (c.throwDir != Dir::None) {
            CHECK(c.throwDir == Dir::W);
            thrownAt = t;
        }
        core::step(w, {core::Command{}, c});
    }
    CHECK(thrownAt == npc.config().reactionTicks()); // after the reaction delay, not before
}

TEST_CASE("option executor: a strafing opponent is followed side by side until the throw") {
    agent::AgentConfig cfg; // ego, option zone level
    cfg.mistakes = 0;
    // The player one row below the NPC's, 8 cells away: not yet in line.
    core::World w = test::worldFromAscii({"............",
                                          "............",
                                          "............",
                                          "............",
                                          "............",
                                          "............",
                                          ".........N..",
                                          ".@..........",
                                          "............"});
    agent::LearningNpc npc(cfg, w.arena, 5);
    npc.computePolicy(0);
    npc.setMode(agent::Mode::Mdp);
    REQUIRE(npc.hasPolicy());
    (void)npc.decide(w, core::kNpc);   // sees where the player stands
    w.chars[core::kPlayer].pos.y -= 1; // the player steps north, into line
    w.chars[core::kNpc].facing = Dir::N;
    int thrownAt = -1;
    for (int t = 0; t < 5 && thrownAt < 0; ++t) {
        CAPTURE(t);
        REQUIRE(w.chars[core::kNpc].pos.y == w.chars[core::kPlayer].pos.y); // the line holds
        const core::Command c = npc.decide(w, core::kNpc);
        if (c.throwDir != Dir::None) {
            CHECK(c.throwDir == Dir::W); // turned to the player with the throw
            thrownAt = t;
        } else {
            CHECK(c.move == Dir::N); // the player keeps strafing north: so does the NPC
        }
        core::step(w, {core::Command{Dir::N, Dir::None}, c});
    }
    CHECK(thrownAt == npc.config().reactionTicks()); // after the reaction delay, not before
}

TEST_CASE("return fire: under threat, a ripening chance is kept only while standing is safe") {
    agent::AgentConfig cfg; // ego, option zone level
    cfg.mistakes = 0;
    test::BoardOptions opts;
    opts.ballOwner = core::kPlayer;
    // A ball on the row beside, coming: the ego level takes over, but it cannot hit a standing
    // NPC, which faces the player in line 10 cells away (default facing: west): a ball the
    // player threw now would arrive in 5 ticks, after the throw is due (3) and a tick to dodge.
    const core::World beside = test::worldFromAscii(
        {"............", "..>.........", "@.........N.", "............", "............"}, opts);
    // 8 cells away, that ball would arrive in 4: the NPC does not wait for its throw.
    const core::World close = test::worldFromAscii(
        {"............", "..>.........", ".@.......N..", "............", "............"}, opts);
    // The same ball on the NPC's own row: it arrives (eta 4) before the throw is due (3 ticks)
    // with a tick left to dodge, so the NPC leaves the line.
    const core::World onRow = test::worldFromAscii(
        {"............", "............", ".@>......N..", "............", "............"}, opts);
    agent::EgoEncoder ego;
    REQUIRE(ego.threatened(ego.encode(beside, core::kNpc)));
    REQUIRE(ego.threatened(ego.encode(onRow, core::kNpc)));
    for (const bool returnFire : {true, false}) {
        CAPTURE(returnFire);
        cfg.returnFire = returnFire;
        agent::LearningNpc npc(cfg, beside.arena, 5);
        npc.computePolicy(0);
        npc.setMode(agent::Mode::Mdp);
        const core::Command keep = npc.decide(beside, core::kNpc);
        if (returnFire) {
            CHECK(keep.move == Dir::None);
        } else {
            CHECK(keep.move != Dir::None); // the takeover's dodge, as before
        }
        agent::LearningNpc npc3(cfg, close.arena, 5);
        npc3.computePolicy(0);
        npc3.setMode(agent::Mode::Mdp);
        CHECK(npc3.decide(close, core::kNpc).move != Dir::None);
        agent::LearningNpc npc2(cfg, onRow.arena, 5);
        npc2.computePolicy(0);
        npc2.setMode(agent::Mode::Mdp);
        CHECK(npc2.decide(onRow, core::kNpc).move != Dir::None);
    }
}

TEST_CASE("engagement: after engageTicks without a throw the FSM moves, until someone throws") {
    agent::AgentConfig cfg;
    cfg.mistakes = 0;
    cfg.fallback = false; // every calm move is the option level's: the FSM moves only to engage
    cfg.engageTicks = 10;
    // A wall between them: nobody can throw.
    core::World w = test::worldFromAscii(
        {"@....#......", ".....#......", ".....#......", ".....#......", ".....#.....N"});
    agent::LearningNpc npc(cfg, w.arena, 5);
    npc.computePolicy(0);
    npc.setMode(agent::Mode::Mdp);
    for (int t = 0; t < cfg.engageTicks; ++t) {
        core::step(w, {core::Command{}, npc.decide(w, core::kNpc)});
    }
    CHECK(npc.fallbackMoves() == 0);
    core::step(w, {core::Command{}, npc.decide(w, core::kNpc)});
    CHECK(npc.fallbackMoves() == 1); // calm for engageTicks: the FSM seeks a line
    // A throw (the player's cooldown rising) ends it: the options move again.
    w.chars[core::kPlayer].cooldown = w.config.throwCooldown;
    const std::int64_t before = npc.fallbackMoves();
    for (int t = 0; t < 3; ++t) {
        core::step(w, {core::Command{}, npc.decide(w, core::kNpc)});
    }
    CHECK(npc.fallbackMoves() == before);

    cfg.engageTicks = 0; // never
    agent::LearningNpc never(cfg, w.arena, 5);
    never.computePolicy(0);
    never.setMode(agent::Mode::Mdp);
    for (int t = 0; t < 50; ++t) {
        core::step(w, {core::Command{}, never.decide(w, core::kNpc)});
    }
    CHECK(never.fallbackMoves() == 0);
}

TEST_CASE("engagement: the walk reaches a throwing line against a standing player") {
    agent::AgentConfig cfg;
    cfg.mistakes = 0;
    cfg.fallback = false;
    cfg.engageTicks = 1;
    // The player stands off every line the NPC has; an obstacle blocks the row between them.
    core::World w = test::worldFromAscii({"............",
                                          "..@.........",
                                          "............",
                                          "............",
                                          "..........#.",
                                          "............",
                                          "...........N"});
    agent::LearningNpc npc(cfg, w.arena, 7);
    npc.computePolicy(0);
    npc.setMode(agent::Mode::Mdp);
    int reached = -1;
    for (int t = 0; t < 30 && reached < 0; ++t) {
        core::Command c = npc.decide(w, core::kNpc);
        c.throwDir = Dir::None; // keep it calm: no throw ends the engagement
        core::step(w, {core::Command{}, c});
        const core::Vec2 me = w.chars[core::kNpc].pos;
        const core::Vec2 them = w.chars[core::kPlayer].pos;
        const int d = core::manhattan(me, them);
        if ((me.x == them.x || me.y == them.y) && d >= cfg.fsm.nearDistance &&
            d <= cfg.fsm.throwRange && core::clearLine(w.arena, me, them)) {
            reached = t;
        }
    }
    CHECK(reached >= 0);
    // The nearest such cell, (11, 1), is 5 steps away, after one calm tick: no dithering.
    CHECK(reached <= 8);
    CHECK(npc.lastSource() == agent::LearningNpc::MoveSource::Engage);
}

TEST_CASE("engagement: against a player in a corner the walk reaches a line, no two-cell cycle") {
    const agent::AgentConfig cfg = engagingConfig();
    // The player stands in a corner. The line cells 4 away are reached through cells beside
    // them where the player is poised to throw, where the ego level takes over (against a
    // kiter in a corner, trained, the NPC cycled between such a cell and the one before it).
    core::World w = test::worldFromAscii({"............",
                                          "............",
                                          "............",
                                          "............",
                                          "............",
                                          "....N.......",
                                          "............",
                                          "............",
                                          "@..........."});
    const auto npc = engagingNpc(cfg, w, 9);
    bool lined = false;
    std::vector<core::Vec2> cells;
    for (int t = 0; t < 40 && !lined; ++t) {
        core::Command c = npc->decide(w, core::kNpc);
        c.throwDir = Dir::None; // keep it calm
        core::step(w, {core::Command{}, c});
        const core::Vec2 at = w.chars[core::kNpc].pos;
        const core::Vec2 them = w.chars[core::kPlayer].pos;
        cells.push_back(at);
        lined =
            (at.x == them.x || at.y == them.y) && core::manhattan(at, them) >= cfg.fsm.nearDistance;
    }
    CHECK(lined);  // it reaches a line instead of cycling between two cells
    int flips = 0; // A-B-A steps
    for (std::size_t i = 2; i < cells.size(); ++i) {
        flips += cells[i] == cells[i - 2] && cells[i] != cells[i - 1] ? 1 : 0;
    }
    CHECK(flips <= 2);
}

TEST_CASE("engagement: an opponent on the move out of throwing range is waited for mid-arena") {
    const agent::AgentConfig cfg = engagingConfig();
    // The default arena's size: the middle's row and column reach every wall within range.
    core::World w = openBoard({0, 7}, {24, 0});
    const core::Vec2 mid{w.arena.width() / 2, w.arena.height() / 2};
    const auto npc = engagingNpc(cfg, w, 9);
    int outOfRange = 0;
    int towardMiddle = 0;
    for (int t = 0; t < 60; ++t) {
        core::Command c = npc->decide(w, core::kNpc);
        c.throwDir = Dir::None; // keep it calm
        const int calm = t + 1;
        const bool standPhase = ((calm - cfg.engageTicks) / 30) % 2 == 1;
        const core::Vec2 at = w.chars[core::kNpc].pos;
        if (standPhase && core::manhattan(at, w.chars[core::kPlayer].pos) > cfg.fsm.throwRange) {
            REQUIRE(npc->lastSource() == agent::LearningNpc::MoveSource::Engage);
            ++outOfRange;
            const bool closer =
                c.move != Dir::None &&
                core::manhattan(core::stepFrom(at, c.move), mid) < core::manhattan(at, mid);
            towardMiddle += closer || core::manhattan(at, mid) <= 1 ? 1 : 0;
        }
        if (!standPhase) {
            c.move = Dir::None; // held in its corner through the walk phase: out of range
        }
        const core::Command pace{t % 2 == 0 ? Dir::S : Dir::N, Dir::None};
        core::step(w, {pace, c});
    }
    CHECK(outOfRange > 5);
    CHECK(towardMiddle == outOfRange); // every such tick: a step to the middle, or there
}

TEST_CASE("engagement: a walk whose way to a line is barred finds another line") {
    const agent::AgentConfig cfg = engagingConfig();
    // The player stands 4 below the NPC's wall row. The nearest line cell, the corner 4 cells
    // from the player, is reached only through the cell beside it, where the player is poised.
    core::World w = openBoard({0, 4}, {2, 0});
    const auto npc = engagingNpc(cfg, w, 9);
    bool lined = false;
    for (int t = 0; t < 60 && !lined; ++t) {
        core::Command c = npc->decide(w, core::kNpc);
        c.throwDir = Dir::None; // keep it calm
        core::step(w, {core::Command{}, c});
        const core::Vec2 at = w.chars[core::kNpc].pos;
        const core::Vec2 them = w.chars[core::kPlayer].pos;
        lined = at.x == them.x || at.y == them.y;
    }
    CHECK(lined); // in line (and its throw ripens), instead of standing by the corner
}

TEST_CASE("engagement: an opponent on the move, in range, is waited for in alternate phases") {
    agent::AgentConfig cfg;
    cfg.mistakes = 0;
    cfg.fallback = false;
    cfg.engageTicks = 1;
    // The player paces between two cells of a pocket no line of 4 or more cells leaves: the walk
    // finds no line-up cell, so what the NPC does in the stand phase is the rule under test.
    core::World w = test::worldFromAscii({".#..........",
                                          ".@#.........",
                                          "..#.........",
                                          ".#..........",
                                          "............",
                                          "........N...",
                                          "............"});
    agent::LearningNpc npc(cfg, w.arena, 9);
    npc.computePolicy(0);
    npc.setMode(agent::Mode::Mdp);
    int walkMoves = 0;
    int standTicks = 0;
    int stood = 0;
    for (int t = 0; t < 90; ++t) {
        core::Command c = npc.decide(w, core::kNpc);
        c.throwDir = Dir::None; // keep it calm
        const int calm = t + 1; // decide() counts this tick as calm
        const bool standPhase = ((calm - cfg.engageTicks) / 30) % 2 == 1;
        const int d = core::manhattan(w.chars[core::kNpc].pos, w.chars[core::kPlayer].pos);
        const bool inRange = d >= cfg.fsm.nearDistance && d <= cfg.fsm.throwRange;
        if (calm > cfg.engageTicks && t > 0) { // t > 0: the opponent's first move seen
            if (standPhase && inRange) {
                ++standTicks;
                stood += c.move == Dir::None &&
                                 npc.lastSource() == agent::LearningNpc::MoveSource::Engage
                             ? 1
                             : 0;
            } else if (!standPhase) {
                walkMoves += c.move != Dir::None ? 1 : 0;
            }
        }
        const core::Command pace{t % 2 == 0 ? Dir::S : Dir::N, Dir::None};
        core::step(w, {pace, c});
    }
    CHECK(standTicks > 20);
    CHECK(stood == standTicks); // every stand-phase tick in range: stands, by the engage rule
    CHECK(walkMoves > 10);      // and in the walk phases it moves
}

TEST_CASE("return fire: in a stalemate, a chance is kept against an opponent merely poised") {
    // The player waits in line 4 cells west with a ball ready (poised: its throw would arrive in
    // 2 ticks), the NPC faces it. The world is not stepped: the same moment, its chance in
    // sight one tick longer at each decide. At the third, the throw is 1 tick from due: the
    // rule for a ball (arrives after the throw is due plus a tick to dodge) refuses to stand.
    const core::World w = row(4);
    agent::EgoEncoder ego;
    REQUIRE(ego.threatened(ego.encode(w, core::kNpc)));
    const auto thirdDecide = [&w](int engageTicks) {
        agent::AgentConfig cfg;
        cfg.mistakes = 0;
        cfg.engageTicks = engageTicks;
        agent::LearningNpc npc(cfg, w.arena, 5);
        npc.computePolicy(0);
        npc.setMode(agent::Mode::Mdp);
        for (int calm = 1; calm <= 2; ++calm) {
            CAPTURE(calm);
            CHECK(npc.decide(w, core::kNpc).move != Dir::None); // dodges the throw it could make
            CHECK(npc.lastSource() != agent::LearningNpc::MoveSource::ReturnFire);
        }
        const core::Command c = npc.decide(w, core::kNpc);
        return std::pair{c.move, npc.lastSource()};
    };
    // Calm for longer than engageTicks (2): a stalemate, and the NPC stands to throw.
    const auto [stands, why] = thirdDecide(2);
    CHECK(stands == Dir::None);
    CHECK(why == agent::LearningNpc::MoveSource::ReturnFire);
    // Not yet a stalemate (engageTicks 100), or the engagement rules off (0): it still dodges.
    for (const int engageTicks : {100, 0}) {
        CAPTURE(engageTicks);
        const auto [move, source] = thirdDecide(engageTicks);
        CHECK(move != Dir::None);
        CHECK(source != agent::LearningNpc::MoveSource::ReturnFire);
    }
    // Closer, where its ball would arrive next tick, the stalemate rule never keeps the chance.
    agent::AgentConfig cfg;
    cfg.mistakes = 0;
    cfg.engageTicks = 2;
    agent::LearningNpc near(cfg, w.arena, 5);
    near.computePolicy(0);
    near.setMode(agent::Mode::Mdp);
    const core::World w2 = row(2);
    for (int calm = 1; calm <= 3; ++calm) {
        (void)near.decide(w2, core::kNpc);
        CHECK(near.lastSource() != agent::LearningNpc::MoveSource::ReturnFire);
    }
}

TEST_CASE("calm moves keep out of point-blank range of an opponent who can throw") {
    agent::AgentConfig cfg;
    cfg.mistakes = 0;
    cfg.fallback = false; // every calm move is the option level's
    cfg.engageTicks = 0;  // the option level moves, never the engagement rule
    core::World w = test::worldFromAscii({"............",
                                          "............",
                                          "............",
                                          "..@.........",
                                          "............",
                                          "............",
                                          "........N..."});
    agent::LearningNpc npc(cfg, w.arena, 11);
    npc.computePolicy(0);
    npc.setMode(agent::Mode::Mdp);
    const int reach = w.config.ballSpeed + 1; // the ball's reach plus the opponent's own step
    int calmMoves = 0;
    for (int t = 0; t < 200; ++t) {
        core::Command c = npc.decide(w, core::kNpc);
        c.throwDir = Dir::None;
        const auto src = npc.lastSource();
        const bool optionMove = src == agent::LearningNpc::MoveSource::Go ||
                                src == agent::LearningNpc::MoveSource::Hold ||
                                src == agent::LearningNpc::MoveSource::Patrol;
        const int before = core::manhattan(w.chars[core::kNpc].pos, w.chars[core::kPlayer].pos);
        core::step(w, {core::Command{}, c}); // the player stands, a ball always ready
        const int after = core::manhattan(w.chars[core::kNpc].pos, w.chars[core::kPlayer].pos);
        if (optionMove && before > reach) {
            ++calmMoves;
            CHECK(after > reach);
        }
    }
    CHECK(calmMoves > 50);
}

TEST_CASE("engagement: in a stand-off a chance that flickers is remembered and taken in line") {
    // The player steps on and off the NPC's row every tick, 6 cells away (out of the poised
    // window): the keyboard model's dance. The NPC faces it; the world is not stepped, so only
    // the NPC's counters move on.
    core::World w = openBoard({4, 7}, {10, 7});
    core::World off = openBoard({4, 8}, {10, 7});
    w.chars[core::kNpc].facing = Dir::W;
    off.chars[core::kNpc].facing = Dir::W;
    const auto firstThrow = [&](agent::AgentConfig cfg, agent::Mode mode) {
        agent::LearningNpc npc(cfg, w.arena, 9);
        npc.computePolicy(0);
        npc.setMode(mode);
        for (int t = 1; t <= 60; ++t) {
            const bool inLine = t % 2 == 1;
            const core::Command c = npc.decide(inLine ? w : off, core::kNpc);
            if (c.throwDir != Dir::None) {
                CHECK(inLine);
                CHECK(c.throwDir == Dir::W);
                return t;
            }
        }
        return 0;
    };
    agent::AgentConfig cfg;
    cfg.mistakes = 0;
    cfg.engageTicks = 20;
    const int t = firstThrow(cfg, agent::Mode::Mdp);
    // Not before the stand-off begins (twice engageTicks calm ticks: the engagement walk has
    // its turn first), and soon after it: the fourth sighting after it began outlasts the
    // reaction of 3.
    CHECK(t > 2 * cfg.engageTicks);
    CHECK(t <= 2 * cfg.engageTicks + 10);
    // The FSM (the training mode), an NPC without the memory (--chance-memory 0) and one that
    // never engages forget every flicker.
    CHECK(firstThrow(cfg, agent::Mode::Fsm) == 0);
    cfg.chanceMemory = 0;
    CHECK(firstThrow(cfg, agent::Mode::Mdp) == 0);
    cfg.chanceMemory = 2;
    cfg.engageTicks = 0;
    CHECK(firstThrow(cfg, agent::Mode::Mdp) == 0);
}
