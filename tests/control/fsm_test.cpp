// The FSM opponent: dodging, the safe-move rule, approach / retreat / wander, throwing, states.
#include "dodge/control/fsm_controller.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/query.hpp"
#include "dodge/core/world.hpp"
#include "support/board.hpp"
#include "support/match.hpp"

#include <cstring>
#include <doctest/doctest.h>
#include <string>
#include <vector>

namespace {

using dodge::control::FsmController;
using dodge::control::IdleController;
using dodge::control::RandomController;
using dodge::core::Command;
using dodge::core::Dir;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::Vec2;
using dodge::core::World;
using dodge::test::BoardOptions;
using dodge::test::render;
using dodge::test::worldFromAscii;

FsmController::Params noMistakes() {
    FsmController::Params p;
    p.mistakeRate = 0.0;
    return p;
}

BoardOptions playerBalls(int speed = 2) {
    BoardOptions o;
    o.ballOwner = kPlayer;
    o.config.ballSpeed = speed;
    return o;
}

/** A ball of the player's, 4 cells from the NPC at (7,5) and coming at it, from each side. */
World incoming(Dir ballDir, int speed) {
    switch (ballDir) {
    case Dir::E:
        return worldFromAscii(
            {
                "@..............",
                "...............",
                "...............",
                "...............",
                "...............",
                "...>...N.......",
                "...............",
                "...............",
                "...............",
                "...............",
                "...............",
            },
            playerBalls(speed));
    case Dir::W:
        return worldFromAscii(
            {
                "@..............",
                "...............",
                "...............",
                "...............",
                "...............",
                ".......N...<...",
                "...............",
                "...............",
                "...............",
                "...............",
                "...............",
            },
            playerBalls(speed));
    case Dir::S:
        return worldFromAscii(
            {
                "@..............",
                ".......v.......",
                "...............",
                "...............",
                "...............",
                ".......N.......",
                "...............",
                "...............",
                "...............",
                "...............",
                "...............",
            },
            playerBalls(speed));
    default:
        return worldFromAscii(
            {
                "@..............",
                "...............",
                "...............",
                "...............",
                "...............",
                ".......N.......",
                "...............",
                "...............",
                "...............",
                ".......^.......",
                "...............",
            },
            playerBalls(speed));
    }
}

bool onLine(Vec2 p, Dir ballDir, Vec2 start) {
    return dodge::core::isVertical(ballDir) ? p.x == start.x : p.y == start.y;
}

} // namespace

TEST_CASE("fsm: dodges a ball coming at it on its line and is not hit (200 seeds)") {
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
        const Dir ballDir = dodge::core::kDirs[seed % 4];
        const int speed = 1 + static_cast<int>((seed / 4) % 3);
        World w = incoming(ballDir, speed);
        const Vec2 start = w.chars[kNpc].pos;
        FsmController fsm(seed, noMistakes());
        IdleController player;
        CAPTURE(seed);
        CAPTURE(dodge::core::dirLetter(ballDir));
        CAPTURE(speed);
        INFO("start:" << render(w));
        const Command first = fsm.decide(w, kNpc);
        CHECK(fsm.state() == FsmController::State::Dodge);
        CHECK(std::string(fsm.reason()) == "ball on my line");
        CHECK((first.move == dodge::core::turnLeft(ballDir) ||
               first.move == dodge::core::turnRight(ballDir)));
        dodge::core::step(w, {player.decide(w, kPlayer), first});
        INFO("after the dodge:" << render(w));
        CHECK_FALSE(onLine(w.chars[kNpc].pos, ballDir, start));
        CHECK_FALSE(w.chars[kNpc].hit);
        for (int t = 0; t < 15; ++t) {
            const auto ev = dodge::core::step(w, {player.decide(w, kPlayer), fsm.decide(w, kNpc)});
            INFO("tick " << t << render(w));
            REQUIRE(ev.hitsTaken[kNpc] == 0);
        }
        CHECK(w.chars[kPlayer].score == 0);
    }
}

TEST_CASE("fsm: against a wall or an obstacle it dodges to the free side") {
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
        CAPTURE(seed);
        // The top wall above, the ball coming from the west: only south is free.
        World w = worldFromAscii(
            {
                "..>....N.......",
                "...............",
                "@..............",
            },
            playerBalls(2));
        FsmController fsm(seed, noMistakes());
        CHECK(fsm.decide(w, kNpc).move == Dir::S);
        // An obstacle below, the ball coming down the column: it may go east or west, not north.
        World v = worldFromAscii(
            {
                "@......v.......",
                "...............",
                ".......N.......",
                ".......#.......",
            },
            playerBalls(2));
        FsmController g(seed, noMistakes());
        const Dir m = g.decide(v, kNpc).move;
        CHECK((m == Dir::E || m == Dir::W));
        // Boxed in sideways (a corridor): it stands rather than walking into the ball.
        World c = worldFromAscii(
            {
                "###############",
                "@..>...N.......",
                "###############",
            },
            playerBalls(2));
        FsmController h(seed, noMistakes());
        const Dir stuck = h.decide(c, kNpc).move;
        INFO(render(c));
        CHECK(stuck != Dir::W);
    }
}

TEST_CASE("fsm: never steps into the path of a ball approaching on the adjacent line") {
    // The player is far up the NPC's column, so approaching means stepping north; a ball flies
    // east along the row just north of the NPC.
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
        const int speed = 1 + static_cast<int>(seed % 2);
        World w = worldFromAscii(
            {
                "...............",
                ".......@.......",
                "...............",
                "...............",
                "...............",
                "...............",
                "...............",
                "...............",
                "...............",
                "...............",
                "...............",
                "...>...........",
                ".......N.......",
                "...............",
            },
            playerBalls(speed));
        FsmController fsm(seed, noMistakes());
        IdleController player;
        CAPTURE(seed);
        CAPTURE(speed);
        INFO(render(w));
        // Control: without the ball the FSM would walk north toward the player.
        {
            World open = w;
            open.balls.clear();
            FsmController twin(seed, noMistakes());
            CHECK(twin.decide(open, kNpc).move == Dir::N);
            CHECK(twin.state() == FsmController::State::Approach);
        }
        for (int t = 0; t < 12; ++t) {
            const Command c = fsm.decide(w, kNpc);
            const Vec2 to = dodge::core::stepFrom(w.chars[kNpc].pos, c.move);
            INFO("tick " << t << ": moves " << dodge::core::dirLetter(c.move) << render(w));
            CHECK_FALSE((c.move != Dir::None && dodge::core::inBallPath(w, kNpc, to, 1)));
            const auto ev = dodge::core::step(w, {player.decide(w, kPlayer), c});
            INFO("tick " << t << render(w));
            REQUIRE(ev.hitsTaken[kNpc] == 0);
        }
    }
}

TEST_CASE("fsm: over a long game every move it makes (without mistakes) avoids a ball's path") {
    dodge::core::GameConfig c;
    c.seed = 12;
    World w = dodge::core::makeWorld(c);
    RandomController player(1);
    FsmController fsm(2, noMistakes());
    int checkedMoves = 0;
    int inDanger = 0;
    for (int t = 0; t < 20000; ++t) {
        if (w.matchOver) {
            dodge::core::startNextMatch(w);
            fsm.reset();
        }
        const Command pc = player.decide(w, kPlayer);
        const Command nc = fsm.decide(w, kNpc);
        if (nc.move != Dir::None) {
            ++checkedMoves;
            const Vec2 to = dodge::core::stepFrom(w.chars[kNpc].pos, nc.move);
            INFO("tick " << t << ": moves " << dodge::core::dirLetter(nc.move) << render(w));
            REQUIRE(dodge::core::canMove(w, kNpc, nc.move));
            REQUIRE_FALSE(dodge::core::inBallPath(w, kNpc, to, 1));
        }
        inDanger += dodge::core::nearestThreat(w, kNpc, 8, 0).found ? 1 : 0;
        dodge::core::step(w, {pc, nc});
    }
    CHECK(checkedMoves > 10000);
    CHECK(inDanger > 100); // the rule was exercised
}

TEST_CASE("fsm: approaches when far, retreats when near, wanders in between") {
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
        CAPTURE(seed);
        SUBCASE("far: approach") {
            const World w = worldFromAscii(
                {
                    "..........................",
                    "..@.......................",
                    "..........................",
                    "..........................",
                    "..........................",
                    "..........................",
                    "..........................",
                    "..........................",
                    "...................N......",
                    "..........................",
                },
                {});
            FsmController fsm(seed, noMistakes());
            const Command c = fsm.decide(w, kNpc);
            INFO(render(w));
            CHECK(fsm.state() == FsmController::State::Approach);
            CHECK(std::string(fsm.reason()) == "opponent far");
            const Vec2 to = dodge::core::stepFrom(w.chars[kNpc].pos, c.move);
            CHECK(dodge::core::manhattan(to, w.chars[kPlayer].pos) <
                  dodge::core::manhattan(w.chars[kNpc].pos, w.chars[kPlayer].pos));
        }
        SUBCASE("near: retreat") {
            const World w = worldFromAscii(
                {
                    "..............",
                    "..............",
                    ".....@........",
                    "......N.......",
                    "..............",
                    "..............",
                },
                {});
            FsmController fsm(seed, noMistakes());
            const Command c = fsm.decide(w, kNpc);
            INFO(render(w));
            CHECK(fsm.state() == FsmController::State::Retreat);
            CHECK(std::string(fsm.reason()) == "opponent near");
            const Vec2 to = dodge::core::stepFrom(w.chars[kNpc].pos, c.move);
            CHECK(dodge::core::manhattan(to, w.chars[kPlayer].pos) > 2);
        }
        SUBCASE("in between: wander") {
            const World w = worldFromAscii(
                {
                    "..............",
                    "..@...........",
                    "..............",
                    "..............",
                    ".......N......",
                    "..............",
                },
                {});
            FsmController fsm(seed, noMistakes());
            const Command c = fsm.decide(w, kNpc);
            CHECK(fsm.state() == FsmController::State::Wander);
            CHECK(c.move != Dir::None);
            CHECK(dodge::core::canMove(w, kNpc, c.move));
        }
    }
}

TEST_CASE("fsm: over a game against an idle player it closes in and keeps some distance") {
    dodge::core::GameConfig c;
    c.seed = 4;
    c.obstacles = 0;
    World w = dodge::core::makeWorld(c);
    IdleController player;
    FsmController fsm(8, noMistakes());
    REQUIRE(dodge::core::manhattan(w.chars[0].pos, w.chars[1].pos) == 20);
    double sum = 0;
    int n = 0;
    int minDistance = 100;
    for (int t = 0; t < 400; ++t) {
        dodge::core::step(w, {player.decide(w, kPlayer), fsm.decide(w, kNpc)});
        if (t >= 50) {
            const int d = dodge::core::manhattan(w.chars[0].pos, w.chars[1].pos);
            sum += d;
            ++n;
            minDistance = std::min(minDistance, d);
        }
    }
    // Between near (4) and far (9), with a little overshoot.
    const double mean = sum / n;
    CAPTURE(mean);
    CHECK(mean >= 3.0);
    CHECK(mean <= 10.5);
    CHECK(minDistance >= 2);
    // It threw, and an idle player in line gets hit.
    CHECK(w.chars[kNpc].score > 0);
}

/** Calls throwFor on an unchanged world until it throws; the tick (1-based) it threw, or 0. */
int ticksToThrow(FsmController& fsm, const World& w, Dir move, Dir* thrown, int maxTicks = 20) {
    for (int t = 1; t <= maxTicks; ++t) {
        const Dir d = fsm.throwFor(w, kNpc, move);
        if (d != Dir::None) {
            *thrown = d;
            return t;
        }
    }
    return 0;
}

TEST_CASE(
    "fsm: fair throwing: in line, facing that way, after the reaction delay, cooldown ready") {
    // A one-row corridor: every move keeps the NPC in line with the player. The NPC starts
    // facing W (towards the player).
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
        CAPTURE(seed);
        World w = worldFromAscii({"@......N......."}, {});
        REQUIRE(w.chars[kNpc].facing == Dir::W);
        FsmController fsm(seed, noMistakes());
        REQUIRE(fsm.params().reactionTicks == 3);
        Dir d = Dir::None;
        // Seen on tick 1, taken 3 ticks later (300 ms at 10 tps): not on sight, as it used to.
        CHECK(ticksToThrow(fsm, w, Dir::None, &d) == 4);
        CHECK(d == Dir::W);
        // A zero reaction throws at once.
        FsmController quick(seed, [] {
            auto p = noMistakes();
            p.reactionTicks = 0;
            return p;
        }());
        CHECK(quick.throwFor(w, kNpc, Dir::None) == Dir::W);
        // Facing away, standing: no throw however long it waits (its arrow is not decoration).
        World away = w;
        away.chars[kNpc].facing = Dir::E;
        FsmController back(seed, noMistakes());
        CHECK(ticksToThrow(back, away, Dir::None, &d) == 0);
        // Turning costs what it costs the player: a step that way, then the throw goes with it.
        CHECK(back.throwFor(away, kNpc, Dir::W) == Dir::W);
        // Moving away from the player while facing it does not throw backwards either.
        FsmController leaving(seed, noMistakes());
        CHECK(ticksToThrow(leaving, w, Dir::E, &d) == 0);
        // Cooldown: none while it runs.
        w.chars[kNpc].cooldown = 30;
        FsmController cooling(seed, noMistakes());
        CHECK(ticksToThrow(cooling, w, Dir::None, &d) == 0);
        // Out of throwRange (12): 14 cells, still 13 after a step west.
        World far = worldFromAscii({"@.............N."}, {});
        FsmController f(seed, noMistakes());
        CHECK(ticksToThrow(f, far, Dir::W, &d) == 0);
        // Vertically: facing W, the player north: only once it faces (moves) north.
        World col = worldFromAscii({"@", ".", ".", ".", "N", "."}, {});
        FsmController v(seed, noMistakes());
        CHECK(ticksToThrow(v, col, Dir::None, &d) == 0);
        CHECK(v.throwFor(col, kNpc, Dir::N) == Dir::N);
    }
}

TEST_CASE("fsm: a chance lost restarts the reaction delay") {
    World w = worldFromAscii({"@......N......."}, {});
    World off = worldFromAscii({"@..............", ".......N......."}, {});
    FsmController fsm(1, noMistakes());
    CHECK(fsm.throwFor(w, kNpc, Dir::None) == Dir::None);
    CHECK(fsm.throwFor(w, kNpc, Dir::None) == Dir::None);
    CHECK(fsm.chanceTicks() == 2);
    CHECK(fsm.throwFor(off, kNpc, Dir::None) == Dir::None);
    CHECK(fsm.chanceTicks() == 0);
    Dir d = Dir::None;
    CHECK(ticksToThrow(fsm, w, Dir::None, &d) == 4);
}

TEST_CASE("fsm: with a memory, a chance that flickers ripens, and is taken only in line") {
    // The player steps on and off the NPC's row every tick (the stand-off the learning NPC
    // remembers chances in): without a memory the count restarts and it never throws.
    World w = worldFromAscii({"@......N......."}, {});
    World off = worldFromAscii({"@..............", ".......N......."}, {});
    const auto flicker = [&](int memory, int gap) {
        FsmController fsm(1, noMistakes());
        for (int t = 1; t <= 40; ++t) {
            const bool inLine = t % (gap + 1) == 1;
            const Dir d = fsm.throwFor(inLine ? w : off, kNpc, Dir::None, 3, memory);
            if (d != Dir::None) {
                CHECK(inLine); // never at a line that is not there
                return t;
            }
        }
        return 0;
    };
    CHECK(flicker(0, 1) == 0);
    // Seen on ticks 1, 3, 5, 7: the fourth sighting is more than the reaction of 3.
    CHECK(flicker(2, 1) == 7);
    CHECK(flicker(2, 2) == 10);
    // Out of sight longer than the memory: forgotten, as without one.
    CHECK(flicker(2, 3) == 0);
    // In sight all along, a memory changes nothing.
    FsmController fsm(1, noMistakes());
    Dir d = Dir::None;
    for (int t = 1; t <= 4 && d == Dir::None; ++t) {
        d = fsm.throwFor(w, kNpc, Dir::None, 3, 2);
        CHECK((d == Dir::None) == (t < 4));
    }
}

TEST_CASE("fsm: when a throw is due it turns to face the opponent, then throws that way") {
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
        CAPTURE(seed);
        // The player 6 cells west (a good distance: wander), the NPC facing E.
        World w = worldFromAscii({"...............", "..@.....N......", "..............."}, {});
        w.chars[kNpc].facing = Dir::E;
        FsmController fsm(seed, noMistakes());
        for (int t = 0; t < 3; ++t) {
            // Keep the world still: only the controller's counters move on.
            (void)fsm.decide(w, kNpc);
        }
        const Command c = fsm.decide(w, kNpc);
        CHECK(fsm.state() == FsmController::State::Aim);
        CHECK(c.move == Dir::W);
        CHECK(c.throwDir == Dir::W);
        // Already facing them: it stands and throws.
        World facing = w;
        facing.chars[kNpc].facing = Dir::W;
        FsmController g(seed, noMistakes());
        for (int t = 0; t < 3; ++t) {
            (void)g.decide(facing, kNpc);
        }
        const Command s = g.decide(facing, kNpc);
        CHECK(s.move == Dir::None);
        CHECK(s.throwDir == Dir::W);
    }
}

TEST_CASE("fsm: does not throw through an obstacle") {
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
        CAPTURE(seed);
        const World blocked = worldFromAscii(
            {
                "...............",
                "...............",
                "..@..#...N.....",
                "...............",
                "...............",
            },
            {});
        FsmController fsm(seed, noMistakes());
        INFO(render(blocked));
        Dir d = Dir::None;
        CHECK(ticksToThrow(fsm, blocked, Dir::None, &d) == 0);
        // Control: the same board without the obstacle is a throw.
        const World open = worldFromAscii(
            {
                "...............",
                "...............",
                "..@......N.....",
                "...............",
                "...............",
            },
            {});
        FsmController g(seed, noMistakes());
        CHECK(ticksToThrow(g, open, Dir::None, &d) == 4);
        CHECK(d == Dir::W);
    }
}

TEST_CASE("fsm: state and reason follow the situation, a new match resets to wander") {
    World w = incoming(Dir::E, 2);
    FsmController fsm(3, noMistakes());
    CHECK(std::string(fsm.reason()) == "start");
    IdleController player;
    fsm.decide(w, kNpc);
    CHECK(fsm.state() == FsmController::State::Dodge);
    CHECK(std::string(dodge::control::stateName(fsm.state())) == "dodge");
    CHECK(std::string(fsm.reason()) == "ball on my line");
    // Play until the ball is gone: the FSM leaves Dodge.
    for (int t = 0; t < 10; ++t) {
        dodge::core::step(w, {player.decide(w, kPlayer), fsm.decide(w, kNpc)});
    }
    INFO(render(w));
    for (const auto& b : w.balls) {
        CHECK(b.owner == kNpc); // the player's ball is gone (the FSM may have thrown since)
    }
    fsm.decide(w, kNpc);
    CHECK(fsm.state() != FsmController::State::Dodge);
    CHECK(std::strcmp(fsm.reason(), "ball on my line") != 0);
    fsm.reset();
    CHECK(fsm.state() == FsmController::State::Wander);
    CHECK(std::string(fsm.reason()) == "new match");
    // A goal takes priority over distance keeping, and it walks there.
    fsm.setGoal(Vec2{12, 9});
    World g = incoming(Dir::E, 2);
    g.balls.clear();
    int guard = 0;
    while (!(g.chars[kNpc].pos == Vec2{12, 9}) && guard++ < 30) {
        dodge::core::step(g, {player.decide(g, kPlayer), fsm.decide(g, kNpc)});
        CHECK(fsm.state() == FsmController::State::Goal);
    }
    CHECK(g.chars[kNpc].pos == Vec2{12, 9});
    CHECK(std::string(dodge::control::stateName(FsmController::State::Goal)) == "goal");
}

TEST_CASE("fsm: is hit clearly less per ball than a random walker (20000 ticks)") {
    // Both NPCs face the same RandomController player (which throws whenever in line) in the
    // default arena. Seen on this code: FSM (default params, 20% mistakes) 0.118 hits per ball
    // (926 balls), random NPC 0.257 (491 balls), a ratio of 0.46. Asserted: FSM below
    // 0.75 x random, with at least 300 balls each.
    dodge::core::GameConfig c;
    c.seed = 2;
    double fsmRate = 0;
    double randomRate = 0;
    std::int64_t fsmBalls = 0;
    std::int64_t randomBalls = 0;
    {
        World w = dodge::core::makeWorld(c);
        RandomController player(11);
        FsmController fsm(12);
        const auto totals = dodge::test::runMatch(w, player, fsm, 20000);
        fsmRate = totals.hitRate(kNpc);
        fsmBalls = totals.thrown[kPlayer];
    }
    {
        World w = dodge::core::makeWorld(c);
        RandomController player(11);
        RandomController npc(12);
        const auto totals = dodge::test::runMatch(w, player, npc, 20000);
        randomRate = totals.hitRate(kNpc);
        randomBalls = totals.thrown[kPlayer];
    }
    CAPTURE(fsmRate);
    CAPTURE(randomRate);
    CAPTURE(fsmBalls);
    CAPTURE(randomBalls);
    MESSAGE("hits per ball: fsm " << fsmRate << " (" << fsmBalls << " balls), random " << randomRate
                                  << " (" << randomBalls << " balls)");
    REQUIRE(fsmBalls > 300);
    REQUIRE(randomBalls > 300);
    CHECK(fsmRate < 0.75 * randomRate);
}
