// Ball flight and lifetime: speed, straight lines, walls and obstacles end it, hits, closest.
#include "dodge/core/world.hpp"
#include "support/board.hpp"

#include <algorithm>
#include <doctest/doctest.h>
#include <vector>

namespace {

using dodge::core::BallEnd;
using dodge::core::Dir;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::TickEvents;
using dodge::core::Vec2;
using dodge::core::World;
using dodge::test::BoardOptions;
using dodge::test::kStand;
using dodge::test::move;
using dodge::test::render;
using dodge::test::step;
using dodge::test::throwAt;
using dodge::test::worldFromAscii;

BoardOptions speed(int s, int owner = kNpc) {
    BoardOptions o;
    o.config.ballSpeed = s;
    o.ballOwner = owner;
    return o;
}

} // namespace

TEST_CASE("core: a ball flies ballSpeed cells per tick in a straight line") {
    for (int s = 1; s <= 3; ++s) {
        CAPTURE(s);
        World w = worldFromAscii(
            {
                "@..................N",
                ">...................",
                "....................",
            },
            speed(s));
        const int id = w.balls[0].id;
        for (int t = 1; t * s <= 19; ++t) {
            const TickEvents ev = step(w, kStand);
            INFO(render(w));
            REQUIRE(w.balls.size() == 1);
            CHECK(w.balls[0].pos == Vec2{t * s, 1});
            CHECK(w.balls[0].dir == Dir::E);
            CHECK(w.balls[0].id == id);
            CHECK(ev.endedCount == 0);
        }
    }
    // Vertical flight too.
    World w = worldFromAscii(
        {
            "@..",
            "...",
            "...",
            "...",
            "..^",
            "..N",
        },
        speed(2, kPlayer));
    step(w, kStand); // the player's ball flies north, away from the NPC
    INFO(render(w));
    REQUIRE(w.balls.size() == 1);
    CHECK(w.balls[0].pos == Vec2{2, 2});
}

TEST_CASE("core: a ball ends on the wall, reported with hit=false and its closest distance") {
    World w = worldFromAscii(
        {
            "@.....",
            ".>....",
            "......",
            ".....N",
        },
        speed(2));
    const int id = w.balls[0].id;
    TickEvents ev = step(w, kStand); // 1 -> 3
    REQUIRE(w.balls.size() == 1);
    CHECK(w.balls[0].pos == Vec2{3, 1});
    ev = step(w, kStand); // 3 -> 5
    REQUIRE(w.balls.size() == 1);
    CHECK(w.balls[0].pos == Vec2{5, 1});
    ev = step(w, kStand); // the wall at x=6
    INFO(render(w));
    CHECK(w.balls.empty());
    REQUIRE(ev.endedCount == 1);
    const BallEnd& end = ev.ended[0];
    CHECK(end.owner == kNpc);
    CHECK(end.id == id);
    CHECK_FALSE(end.hit);
    CHECK(end.closest == 2); // where it started, (1,1); from there on it only flew away
    CHECK(ev.hitsTaken[kPlayer] == 0);
    CHECK(w.chars[kNpc].score == 0);
}

TEST_CASE("core: a ball ends in the middle of its tick when the wall comes first") {
    World v = worldFromAscii(
        {
            "@.>..",
            "N....",
        },
        speed(3, kPlayer));
    const TickEvents ev = step(v, kStand); // (3,0), (4,0), then the wall
    INFO(render(v));
    CHECK(v.balls.empty());
    REQUIRE(ev.endedCount == 1);
    CHECK_FALSE(ev.ended[0].hit);
}

TEST_CASE("core: a ball ends on an obstacle") {
    World v = worldFromAscii(
        {
            "N.......",
            ".>...#..",
            "@.......",
        },
        speed(2, kNpc));
    step(v, kStand); // 1 -> 3
    REQUIRE(v.balls.size() == 1);
    TickEvents ev = step(v, kStand); // 3 -> 4, then (5,1) is an obstacle
    INFO(render(v));
    CHECK(v.balls.empty());
    REQUIRE(ev.endedCount == 1);
    CHECK_FALSE(ev.ended[0].hit);
    CHECK(ev.ended[0].owner == kNpc);
    CHECK(ev.ended[0].closest == 2); // where it started: (1,1) is 2 from the player at (0,2)
}

TEST_CASE("core: a ball passes through its own thrower") {
    World w = worldFromAscii({">.@.....N."}, speed(1, kPlayer));
    step(w, kStand);
    step(w, kStand); // the ball is now in the thrower's cell
    INFO(render(w));
    REQUIRE(w.balls.size() == 1);
    CHECK(w.balls[0].pos == Vec2{2, 0});
    CHECK(w.chars[kPlayer].score == 0);
    CHECK_FALSE(w.chars[kPlayer].hit);
    step(w, kStand);
    REQUIRE(w.balls.size() == 1);
    CHECK(w.balls[0].pos == Vec2{3, 0});
    // It flies on and hits the NPC at x=8.
    int hits = 0;
    for (int t = 0; t < 10; ++t) {
        hits += step(w, kStand).hitsTaken[kNpc];
    }
    CHECK(hits == 1);
    CHECK(w.chars[kPlayer].score == 1);
    CHECK(w.chars[kNpc].score == 0);
}

TEST_CASE("core: a new ball flies ballSpeed cells in its throw tick") {
    for (int s = 1; s <= 4; ++s) {
        CAPTURE(s);
        World w = worldFromAscii(
            {
                "..@.........",
                "...........N",
            },
            speed(s));
        const TickEvents ev = step(w, throwAt(Dir::E));
        INFO(render(w));
        CHECK(ev.threw[kPlayer]);
        REQUIRE(w.balls.size() == 1);
        CHECK(w.balls[0].pos == Vec2{2 + s, 0});
        CHECK(w.balls[0].owner == kPlayer);
        CHECK(w.balls[0].dir == Dir::E);
    }
    // The throw starts where this tick's move lands.
    World w = worldFromAscii(
        {
            "..@.........",
            "...........N",
        },
        speed(2));
    step(w, dodge::core::Command{Dir::E, Dir::E});
    INFO(render(w));
    REQUIRE(w.balls.size() == 1);
    CHECK(w.balls[0].pos == Vec2{5, 0});
    // A throw straight into the wall ends at once, still a throw.
    World v = worldFromAscii({"@...", "...N"}, speed(2));
    const TickEvents ev = step(v, throwAt(Dir::N));
    CHECK(ev.threw[kPlayer]);
    CHECK(v.balls.empty());
    REQUIRE(ev.endedCount == 1);
    CHECK_FALSE(ev.ended[0].hit);
    CHECK(ev.ended[0].owner == kPlayer);
    CHECK(v.chars[kPlayer].cooldown > 0);
}

TEST_CASE("core: a ball thrown at an adjacent target hits in the throw tick") {
    World w = worldFromAscii({".@N."}, speed(2));
    const TickEvents ev = step(w, throwAt(Dir::E));
    INFO(render(w));
    CHECK(ev.hitsTaken[kNpc] == 1);
    CHECK(w.chars[kPlayer].score == 1);
    CHECK(w.balls.empty());
}

TEST_CASE("core: a target walking into a ball is hit") {
    SUBCASE("into a ball flying away") {
        // The ball flies east, away from the player; the player steps onto it.
        World w = worldFromAscii({"N@>......."}, speed(2, kNpc));
        const TickEvents ev = step(w, move(Dir::E));
        INFO(render(w));
        CHECK(ev.hitsTaken[kPlayer] == 1);
        CHECK(w.chars[kPlayer].hit);
        CHECK(w.chars[kNpc].score == 1);
        CHECK(w.balls.empty());
    }
    SUBCASE("into a ball flying across") {
        World w = worldFromAscii(
            {
                "N.........",
                "..@v......",
                "..........",
            },
            speed(1, kNpc));
        // The ball flies south, across the player's way; the player steps east onto it.
        const TickEvents ev = step(w, move(Dir::E));
        INFO(render(w));
        CHECK(ev.hitsTaken[kPlayer] == 1);
    }
    SUBCASE("swap: ball and target crossing, speed 1") {
        World w = worldFromAscii({"N.@<......"}, speed(1, kNpc));
        const TickEvents ev = step(w, move(Dir::E));
        INFO(render(w));
        CHECK(ev.hitsTaken[kPlayer] == 1);
        CHECK(w.chars[kNpc].score == 1);
    }
    SUBCASE("crossing at speed 2: the target steps into the ball's path this tick") {
        World w = worldFromAscii({"N.@.<....."}, speed(2, kNpc));
        const TickEvents ev = step(w, move(Dir::E));
        INFO(render(w));
        CHECK(ev.hitsTaken[kPlayer] == 1);
    }
    SUBCASE("crossing at speed 3 with the ball three cells away") {
        World w = worldFromAscii({"N.@..<...."}, speed(3, kNpc));
        const TickEvents ev = step(w, move(Dir::E));
        INFO(render(w));
        CHECK(ev.hitsTaken[kPlayer] == 1);
    }
    SUBCASE("the NPC crossing a player's ball") {
        World w = worldFromAscii({"@....>N..."}, speed(1, kPlayer));
        const TickEvents ev = step(w, kStand, move(Dir::W));
        INFO(render(w));
        CHECK(ev.hitsTaken[kNpc] == 1);
        CHECK(w.chars[kPlayer].score == 1);
    }
}

TEST_CASE("core: stepping off the line dodges, the ball flies on") {
    World w = worldFromAscii(
        {
            "N.........",
            "....@.<...",
            "..........",
        },
        speed(2, kNpc));
    const TickEvents ev = step(w, move(Dir::S));
    INFO(render(w));
    CHECK(ev.hitsTaken[kPlayer] == 0);
    REQUIRE(w.balls.size() == 1);
    CHECK(w.balls[0].pos == Vec2{4, 1});
    CHECK(w.balls[0].closest == 1);
    step(w, kStand);
    step(w, kStand);
    const TickEvents end = step(w, kStand);
    CHECK(w.balls.empty());
    REQUIRE(end.endedCount == 1);
    CHECK_FALSE(end.ended[0].hit);
    CHECK(end.ended[0].closest == 1);
}

TEST_CASE("core: closest distance: the nearest the ball came to its target") {
    // The NPC's ball flies east along row 0, the player stands at (5,2): closest 2 at x=5.
    World w = worldFromAscii(
        {
            ">.........",
            "..........",
            ".....@...N",
        },
        speed(1, kNpc));
    TickEvents ev;
    int guard = 0;
    while (ev.endedCount == 0 && guard++ < 20) {
        ev = step(w, kStand);
    }
    INFO(render(w));
    REQUIRE(ev.endedCount == 1);
    CHECK(ev.ended[0].closest == 2);
    CHECK_FALSE(ev.ended[0].hit);
    // A thrown ball: the player throws north past the NPC one column away.
    World v = worldFromAscii(
        {
            "..........",
            "..........",
            "...N......",
            "..........",
            "..@.......",
        },
        speed(2, kNpc));
    ev = step(v, throwAt(Dir::N)); // from (2,4), 3 away: (2,3) 2 away, (2,2) 1 away
    REQUIRE(v.balls.size() == 1);
    CHECK(v.balls[0].closest == 1);
    ev = step(v, kStand); // (2,1), (2,0)
    ev = step(v, kStand);
    REQUIRE(ev.endedCount == 1);
    CHECK(ev.ended[0].closest == 1);
    CHECK(ev.ended[0].owner == kPlayer);
    // A hit reports closest 0.
    World h = worldFromAscii({"@...<N"}, speed(2, kNpc));
    ev = step(h, kStand);
    ev = step(h, kStand);
    REQUIRE(ev.endedCount == 1);
    CHECK(ev.ended[0].hit);
    CHECK(ev.ended[0].closest == 0);
}

TEST_CASE("core: ball ids are unique and in throw order") {
    BoardOptions o = speed(1);
    o.config.throwCooldown = 0;
    World w = worldFromAscii(
        {
            "@.........",
            "..........",
            ".........N",
        },
        o);
    step(w, throwAt(Dir::E), throwAt(Dir::W));
    step(w, throwAt(Dir::S), throwAt(Dir::N));
    INFO(render(w));
    REQUIRE(w.balls.size() == 4);
    std::vector<int> ids;
    for (const auto& b : w.balls) {
        ids.push_back(b.id);
    }
    std::sort(ids.begin(), ids.end());
    CHECK(ids == std::vector<int>{0, 1, 2, 3});
    CHECK(w.nextBallId == 4);
}

TEST_CASE("core: every ball that leaves play is reported in TickEvents::ended") {
    // Invariant per tick: balls before + balls thrown - balls after == ended balls.
    SUBCASE("over a random game") {
        dodge::core::GameConfig c;
        c.seed = 8;
        c.throwCooldown = 2;
        World w = dodge::core::makeWorld(c);
        dodge::core::Rng rng(8);
        for (int t = 0; t < 3000; ++t) {
            if (w.matchOver) {
                dodge::core::startNextMatch(w);
            }
            const auto before = static_cast<int>(w.balls.size());
            auto any = [&] { return dodge::core::dirFromIndex(rng.below(5)); };
            const TickEvents ev = dodge::core::step(
                w, {dodge::core::Command{any(), any()}, dodge::core::Command{any(), any()}});
            const int thrown = (ev.threw[0] ? 1 : 0) + (ev.threw[1] ? 1 : 0);
            INFO("tick " << t << render(w));
            REQUIRE(before + thrown - static_cast<int>(w.balls.size()) == ev.endedCount);
        }
    }
    SUBCASE("the most balls a side can have, meeting the wall in the same tick") {
        // Walking west at 1 cell per tick and throwing west every tick at ball speed 1 keeps all
        // the balls in one cell; they reach the wall together. 20 balls are asked for: the
        // engine caps a side at kMaxBallsPerSide (7), so the event array always has room.
        BoardOptions o = speed(1, kPlayer);
        o.config.throwCooldown = 0;
        o.config.maxBallsPerSide = 20;
        World w = worldFromAscii(
            {
                "..............................@.........",
                "........................................",
                "N.......................................",
            },
            o);
        int thrown = 0;
        int ended = 0;
        int mostInOneTick = 0;
        for (int t = 0; t < 40; ++t) {
            const auto before = static_cast<int>(w.balls.size());
            const TickEvents ev =
                step(w, dodge::core::Command{Dir::W, t < 20 ? Dir::W : Dir::None});
            thrown += ev.threw[kPlayer] ? 1 : 0;
            ended += ev.endedCount;
            const int gone =
                before + (ev.threw[kPlayer] ? 1 : 0) - static_cast<int>(w.balls.size());
            mostInOneTick = std::max(mostInOneTick, gone);
            INFO("tick " << t << render(w));
            CHECK(gone == ev.endedCount);
        }
        CHECK(thrown == dodge::core::kMaxBallsPerSide);
        CHECK(mostInOneTick == dodge::core::kMaxBallsPerSide);
        CHECK(ended == thrown);
    }
}
