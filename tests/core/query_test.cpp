// Queries: nearestThreat, inBallPath, clearLine, inLine, canMove, dominantDir.
#include "dodge/core/query.hpp"
#include "support/board.hpp"

#include <doctest/doctest.h>

namespace {

using dodge::core::Dir;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::Threat;
using dodge::core::Vec2;
using dodge::core::World;
using dodge::test::BoardOptions;
using dodge::test::render;
using dodge::test::worldFromAscii;

BoardOptions owned(int owner, int speed = 2) {
    BoardOptions o;
    o.ballOwner = owner;
    o.config.ballSpeed = speed;
    return o;
}

/** The player's threat on a board where every ball is the NPC's. */
Threat threatOf(const World& w, int window = 8, int lateral = 1) {
    return dodge::core::nearestThreat(w, kPlayer, window, lateral);
}

} // namespace

TEST_CASE("core: nearestThreat finds a ball on my line coming at me") {
    const World w = worldFromAscii(
        {
            "N...........",
            "............",
            "............",
            ".....@....<.",
            "............",
        },
        owned(kNpc));
    INFO(render(w));
    const Threat t = threatOf(w);
    REQUIRE(t.found);
    CHECK(t.ball == 0);
    CHECK(t.dir == Dir::W);
    CHECK(t.along == 5);
    CHECK(t.offset == 0);
    CHECK(t.eta == 3); // 5 cells at 2 per tick
    // With lateral 0 it is still found (it is on the line).
    CHECK(threatOf(w, 8, 0).found);
    // Speed 1: eta equals the distance.
    World slow = w;
    slow.config.ballSpeed = 1;
    CHECK(threatOf(slow).eta == 5);
}

TEST_CASE("core: nearestThreat in all four directions") {
    const World w = worldFromAscii(
        {
            "N....v......",
            "............",
            "............",
            "............",
            ".....@......",
            "............",
            "......^.....",
            "............",
        },
        owned(kNpc));
    INFO(render(w));
    // The south-flying ball on my column, 4 away; the north-flying one on the next column, 2 away.
    const Threat onLine = threatOf(w, 8, 0);
    REQUIRE(onLine.found);
    CHECK(onLine.dir == Dir::S);
    CHECK(onLine.along == 4);
    CHECK(onLine.offset == 0);
    const Threat any = threatOf(w, 8, 1);
    REQUIRE(any.found);
    CHECK(any.dir == Dir::N);
    CHECK(any.along == 2);
    CHECK(any.offset == 1); // x of the ball minus mine
    CHECK(any.eta == 1);
    World east = worldFromAscii({"N.........", "..>...@..."}, owned(kNpc));
    const Threat e = threatOf(east);
    REQUIRE(e.found);
    CHECK(e.dir == Dir::E);
    CHECK(e.along == 4);
}

TEST_CASE("core: nearestThreat sees a ball on an adjacent line (offset +1 and -1)") {
    for (const int offset : {-1, 1}) {
        CAPTURE(offset);
        World w = worldFromAscii(
            {
                "N...........",
                "............",
                "............",
                ".....@......",
                "............",
                "............",
            },
            owned(kNpc));
        w.balls.push_back(dodge::core::Ball{{10, 3 + offset}, Dir::W, kNpc, 0, 99});
        INFO(render(w));
        const Threat t = threatOf(w, 8, 1);
        REQUIRE(t.found);
        CHECK(t.offset == offset);
        CHECK(t.along == 5);
        CHECK_FALSE(threatOf(w, 8, 0).found);
        // Two lines away: only with lateral 2.
        w.balls[0].pos.y = 3 + 2 * offset;
        CHECK_FALSE(threatOf(w, 8, 1).found);
        CHECK(threatOf(w, 8, 2).found);
    }
}

TEST_CASE("core: nearestThreat ignores own balls, balls flying away, hidden and distant ones") {
    SUBCASE("my own ball") {
        const World w = worldFromAscii({"N.........", "...@....<."}, owned(kPlayer));
        CHECK_FALSE(threatOf(w).found);
        // The NPC, at x=0 one row up, sees its opponent's ball coming.
        const Threat npc = dodge::core::nearestThreat(w, kNpc, 10, 1);
        REQUIRE(npc.found);
        CHECK(npc.along == 8);
        CHECK(npc.offset == 1);
    }
    SUBCASE("balls flying away") {
        const World w = worldFromAscii(
            {
                "N.........",
                ".<.@....>.",
                "...v......",
            },
            owned(kNpc));
        INFO(render(w));
        CHECK_FALSE(threatOf(w).found);
    }
    SUBCASE("a ball that has passed my line") {
        const World w = worldFromAscii(
            {
                "N.........",
                "...@......",
                ".<........",
            },
            owned(kNpc));
        CHECK_FALSE(threatOf(w).found);
    }
    SUBCASE("behind an obstacle on my line") {
        const World w = worldFromAscii({"N.........", "...@..#.<."}, owned(kNpc));
        INFO(render(w));
        CHECK_FALSE(threatOf(w).found);
        // The same without the obstacle is a threat.
        CHECK(threatOf(worldFromAscii({"N.........", "...@....<."}, owned(kNpc))).found);
    }
    SUBCASE("behind an obstacle on the adjacent line") {
        const World w = worldFromAscii(
            {
                "N.........",
                "...@......",
                "......#.<.",
            },
            owned(kNpc));
        CHECK_FALSE(threatOf(w).found);
    }
    SUBCASE("an obstacle on the crossing cell beside me") {
        const World w = worldFromAscii(
            {
                "N.........",
                "...@......",
                "...#....<.",
            },
            owned(kNpc));
        CHECK_FALSE(threatOf(w).found);
    }
    SUBCASE("an obstacle behind the ball does not hide it") {
        const World w = worldFromAscii({"N.........", "...@....<#"}, owned(kNpc));
        CHECK(threatOf(w).found);
    }
    SUBCASE("outside the window") {
        const World w = worldFromAscii({"N..........", "@........<."}, owned(kNpc));
        CHECK(threatOf(w, 9).found);
        CHECK(threatOf(w, 9).along == 9);
        CHECK_FALSE(threatOf(w, 8).found);
    }
}

TEST_CASE("core: nearestThreat: a ball beside me (along 0) still threatens a step onto its line") {
    for (const Dir d : {Dir::W, Dir::E}) {
        World w = worldFromAscii(
            {
                "N.........",
                "...@......",
                "..........",
            },
            owned(kNpc));
        w.balls.push_back(dodge::core::Ball{{3, 2}, d, kNpc, 0, 1});
        CAPTURE(dodge::core::dirLetter(d));
        INFO(render(w));
        const Threat t = threatOf(w, 8, 1);
        REQUIRE(t.found);
        CHECK(t.along == 0);
        CHECK(t.offset == 1);
        CHECK(t.eta == 1);
        CHECK_FALSE(threatOf(w, 8, 0).found);
        // And indeed: stepping south onto it is a hit.
        World s = w;
        const auto ev = dodge::test::step(s, dodge::test::move(Dir::S));
        CHECK(ev.hitsTaken[kPlayer] == 1);
    }
}

TEST_CASE("core: nearestThreat picks the most urgent ball") {
    // A far ball on my line (eta 3) and a near one on the next line (eta 1): the near one.
    const World w = worldFromAscii(
        {
            "N...........",
            ".....@....<.",
            ".......<....",
        },
        owned(kNpc));
    INFO(render(w));
    const Threat t = threatOf(w, 8, 1);
    REQUIRE(t.found);
    CHECK(t.ball == 1);
    CHECK(t.eta == 1);
    // Same eta: the one on my line beats the one beside it.
    const World v = worldFromAscii(
        {
            "N...........",
            ".....@.<....",
            ".......<....",
        },
        owned(kNpc));
    const Threat u = threatOf(v, 8, 1);
    REQUIRE(u.found);
    CHECK(u.ball == 0);
    CHECK(u.offset == 0);
}

TEST_CASE("core: inBallPath: cells an opponent ball reaches within the horizon") {
    const World w = worldFromAscii(
        {
            "N...........",
            ".....@....<.",
            "............",
        },
        owned(kNpc));
    INFO(render(w));
    const Vec2 me{5, 1};
    // 5 cells away at 2 per tick: reached in 3 ticks.
    CHECK_FALSE(dodge::core::inBallPath(w, kPlayer, me, 2));
    CHECK(dodge::core::inBallPath(w, kPlayer, me, 3));
    // Exactly at the reach: 4 cells in 2 ticks.
    CHECK(dodge::core::inBallPath(w, kPlayer, {6, 1}, 2));
    CHECK_FALSE(dodge::core::inBallPath(w, kPlayer, {5, 1}, 2));
    // The ball's own cell, and a cell behind it.
    CHECK(dodge::core::inBallPath(w, kPlayer, {10, 1}, 1));
    CHECK_FALSE(dodge::core::inBallPath(w, kPlayer, {11, 1}, 5));
    // The next row is never in this ball's path.
    for (int x = 0; x < 12; ++x) {
        CHECK_FALSE(dodge::core::inBallPath(w, kPlayer, {x, 2}, 10));
    }
    // The NPC's own ball is no danger to the NPC.
    CHECK_FALSE(dodge::core::inBallPath(w, kNpc, {5, 1}, 10));
    CHECK_FALSE(dodge::core::inBallPath(w, kNpc, {10, 1}, 10));
    // An obstacle in between shields the cell.
    World o = w;
    o.arena.setObstacle({7, 1}, true);
    CHECK_FALSE(dodge::core::inBallPath(o, kPlayer, {6, 1}, 5));
    CHECK(dodge::core::inBallPath(o, kPlayer, {8, 1}, 5));
    // Vertical.
    const World v = worldFromAscii(
        {
            "N..v.",
            ".....",
            ".....",
            "...@.",
        },
        owned(kNpc));
    CHECK(dodge::core::inBallPath(v, kPlayer, {3, 2}, 1));
    CHECK(dodge::core::inBallPath(v, kPlayer, {3, 3}, 2));
    CHECK_FALSE(dodge::core::inBallPath(v, kPlayer, {3, 3}, 1));
    CHECK_FALSE(dodge::core::inBallPath(v, kPlayer, {2, 2}, 5));
}

TEST_CASE("core: clearLine and inLine") {
    const World w = worldFromAscii(
        {
            "@....#....",
            "..........",
            ".....#...N",
        },
        {});
    const auto& a = w.arena;
    CHECK(dodge::core::clearLine(a, {0, 1}, {9, 1}));
    CHECK(dodge::core::clearLine(a, {9, 1}, {0, 1}));
    CHECK_FALSE(dodge::core::clearLine(a, {0, 0}, {9, 0}));
    CHECK_FALSE(dodge::core::clearLine(a, {9, 2}, {0, 2}));
    CHECK(dodge::core::clearLine(a, {0, 0}, {4, 0}));
    // The endpoints are not "between".
    CHECK(dodge::core::clearLine(a, {0, 0}, {5, 0}));
    CHECK(dodge::core::clearLine(a, {5, 0}, {5, 2})); // two obstacles, but (5,1) is free
    // Columns.
    CHECK(dodge::core::clearLine(a, {3, 0}, {3, 2}));
    CHECK(dodge::core::clearLine(a, {4, 2}, {4, 0}));
    // Diagonals are never a line; a cell and itself, and neighbours, are.
    CHECK_FALSE(dodge::core::clearLine(a, {0, 0}, {1, 1}));
    CHECK(dodge::core::clearLine(a, {2, 1}, {2, 1}));
    CHECK(dodge::core::clearLine(a, {2, 1}, {3, 1}));
    CHECK(dodge::core::inLine(a, {0, 1}, {9, 1}));
    CHECK_FALSE(dodge::core::inLine(a, {0, 0}, {9, 0}));
    CHECK_FALSE(dodge::core::inLine(a, {0, 0}, {9, 2}));
}

TEST_CASE("core: canMove and dominantDir") {
    const World w = worldFromAscii(
        {
            "@N..",
            "#...",
        },
        {});
    CHECK_FALSE(dodge::core::canMove(w, kPlayer, Dir::E)); // the NPC
    CHECK_FALSE(dodge::core::canMove(w, kPlayer, Dir::S)); // obstacle
    CHECK_FALSE(dodge::core::canMove(w, kPlayer, Dir::N)); // wall
    CHECK(dodge::core::canMove(w, kPlayer, Dir::None));
    CHECK(dodge::core::canMove(w, kNpc, Dir::S));
    CHECK(dodge::core::canMove(w, kNpc, Dir::E));
    CHECK_FALSE(dodge::core::canMove(w, kNpc, Dir::W));
    CHECK(dodge::core::dominantDir({0, 0}, {3, 1}) == Dir::E);
    CHECK(dodge::core::dominantDir({0, 0}, {-3, 1}) == Dir::W);
    CHECK(dodge::core::dominantDir({0, 0}, {1, 3}) == Dir::S);
    CHECK(dodge::core::dominantDir({0, 0}, {1, -3}) == Dir::N);
    CHECK(dodge::core::dominantDir({0, 0}, {2, 2}) == Dir::E); // x on ties
    CHECK(dodge::core::dominantDir({4, 4}, {4, 4}) == Dir::None);
}
