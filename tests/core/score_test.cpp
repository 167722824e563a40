// Hits and score, the end of a match, the next match; throw cooldown and the per-side ball cap.
#include "dodge/core/world.hpp"
#include "support/board.hpp"

#include <doctest/doctest.h>

namespace {

using dodge::core::Dir;
using dodge::core::GameConfig;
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

BoardOptions rules(int scoreLimit, int timeLimit) {
    BoardOptions o;
    o.config.scoreLimit = scoreLimit;
    o.config.timeLimit = timeLimit;
    return o;
}

/** Player at x=0, NPC at x=5 of one row; ball speed 2 (the default). */
World duel(BoardOptions o = {}) {
    return worldFromAscii({"@....N"}, o);
}

} // namespace

TEST_CASE("core: a hit scores for the thrower, marks the target for that tick, ends the ball") {
    World w = duel();
    TickEvents ev = step(w, kStand, throwAt(Dir::W)); // ball: 5 -> 4 -> 3
    REQUIRE(w.balls.size() == 1);
    const int id = w.balls[0].id;
    CHECK(ev.threw[kNpc]);
    ev = step(w, kStand); // 3 -> 1
    INFO(render(w));
    CHECK_FALSE(w.chars[kPlayer].hit);
    CHECK(ev.hitsTaken[kPlayer] == 0);
    ev = step(w, kStand); // 1 -> 0: the player
    INFO(render(w));
    CHECK(ev.hitsTaken[kPlayer] == 1);
    CHECK(ev.hitsTaken[kNpc] == 0);
    CHECK(w.chars[kPlayer].hit);
    CHECK_FALSE(w.chars[kNpc].hit);
    CHECK(w.chars[kNpc].score == 1);
    CHECK(w.chars[kPlayer].score == 0);
    CHECK(w.balls.empty());
    REQUIRE(ev.endedCount == 1);
    CHECK(ev.ended[0].hit);
    CHECK(ev.ended[0].owner == kNpc);
    CHECK(ev.ended[0].id == id);
    // The mark lasts exactly one tick.
    ev = step(w, kStand);
    CHECK_FALSE(w.chars[kPlayer].hit);
    CHECK(ev.hitsTaken[kPlayer] == 0);
    CHECK(w.chars[kNpc].score == 1);
}

TEST_CASE("core: two balls hitting in one tick score two") {
    BoardOptions o;
    o.ballOwners = {kNpc, kNpc};
    World w = worldFromAscii(
        {
            "...v..",
            "......",
            "N..@.<",
        },
        o);
    const TickEvents ev = step(w, kStand);
    INFO(render(w));
    CHECK(ev.hitsTaken[kPlayer] == 2);
    CHECK(w.chars[kNpc].score == 2);
    CHECK(ev.endedCount == 2);
    CHECK(w.balls.empty());
}

TEST_CASE("core: the match ends at the score limit with the scorer as winner") {
    SUBCASE("the NPC wins 1:0") {
        World w = duel(rules(1, 0));
        TickEvents ev;
        ev = step(w, kStand, throwAt(Dir::W));
        ev = step(w, kStand);
        CHECK_FALSE(w.matchOver);
        CHECK_FALSE(ev.matchOver);
        ev = step(w, kStand);
        INFO(render(w));
        CHECK(ev.matchOver);
        CHECK(ev.winner == kNpc);
        CHECK(w.matchOver);
        CHECK(w.winner == kNpc);
    }
    SUBCASE("the player wins 3:0, not before the third hit") {
        BoardOptions o = rules(3, 0);
        o.config.throwCooldown = 0;
        World w = worldFromAscii({".@N."}, o);
        for (int hit = 1; hit <= 3; ++hit) {
            CAPTURE(hit);
            const TickEvents ev = step(w, throwAt(Dir::E));
            CHECK(w.chars[kPlayer].score == hit);
            CHECK(ev.matchOver == (hit == 3));
            CHECK(w.matchOver == (hit == 3));
        }
        CHECK(w.winner == kPlayer);
    }
    SUBCASE("both reach the limit in the same tick: a draw") {
        World w = worldFromAscii({"@.N"}, rules(1, 0));
        const TickEvents ev = step(w, throwAt(Dir::E), throwAt(Dir::W));
        INFO(render(w));
        CHECK(w.chars[kPlayer].score == 1);
        CHECK(w.chars[kNpc].score == 1);
        CHECK(ev.matchOver);
        CHECK(ev.winner == -1);
        CHECK(w.winner == -1);
    }
}

TEST_CASE("core: the match ends at the time limit: the leader wins, a tie is a draw") {
    SUBCASE("0:0 is a draw after exactly timeLimit ticks") {
        World w = duel(rules(10, 5));
        for (int t = 1; t <= 4; ++t) {
            CHECK_FALSE(step(w, kStand).matchOver);
        }
        CHECK_FALSE(w.matchOver);
        const TickEvents ev = step(w, kStand);
        CHECK(ev.matchOver);
        CHECK(ev.winner == -1);
        CHECK(w.matchOver);
        CHECK(w.winner == -1);
        CHECK(w.matchTick == 5);
    }
    SUBCASE("the player leads 2:1 at the bell") {
        World w = duel(rules(10, 3));
        w.chars[kPlayer].score = 2;
        w.chars[kNpc].score = 1;
        step(w, kStand);
        step(w, kStand);
        const TickEvents ev = step(w, kStand);
        CHECK(ev.matchOver);
        CHECK(ev.winner == kPlayer);
    }
    SUBCASE("the NPC scores in the last tick and wins 1:0") {
        World w = duel(rules(10, 3));
        step(w, kStand, throwAt(Dir::W));
        step(w, kStand);
        const TickEvents ev = step(w, kStand);
        INFO(render(w));
        CHECK(ev.hitsTaken[kPlayer] == 1);
        CHECK(ev.matchOver);
        CHECK(ev.winner == kNpc);
    }
    SUBCASE("timeLimit 0 and scoreLimit 0: no end") {
        World w = duel(rules(0, 0));
        w.chars[kNpc].score = 1000;
        for (int t = 0; t < 3000; ++t) {
            REQUIRE_FALSE(step(w, kStand).matchOver);
        }
    }
}

TEST_CASE("core: step on a finished match changes nothing") {
    World w = duel(rules(1, 0));
    step(w, kStand, throwAt(Dir::W));
    step(w, kStand, move(Dir::W));
    step(w, kStand);
    REQUIRE(w.matchOver);
    // A ball in flight at the end stays frozen too.
    w.balls.push_back(dodge::core::Ball{{2, 0}, Dir::E, kPlayer, w.nextBallId++, 3});
    const World before = w;
    for (int t = 0; t < 5; ++t) {
        const TickEvents ev = step(w, {Dir::E, Dir::E}, {Dir::W, Dir::W});
        CHECK_FALSE(ev.moved[kPlayer]);
        CHECK_FALSE(ev.threw[kNpc]);
        CHECK(ev.endedCount == 0);
    }
    INFO(render(w));
    CHECK(w == before);
}

TEST_CASE("core: startNextMatch resets positions, scores and balls, keeps arena and RNG") {
    GameConfig c;
    c.seed = 31;
    c.obstacles = 8;
    c.scoreLimit = 1;
    World w = dodge::core::makeWorld(c);
    const World fresh = w;
    // Play a little: both move and throw, and something draws from the world's generator
    // (whatever it drew must be kept by the restart, not rewound).
    for (int t = 0; t < 6; ++t) {
        w.rng.next();
        step(w, {t % 2 == 0 ? Dir::N : Dir::E, Dir::N}, {Dir::S, t == 0 ? Dir::W : Dir::None});
    }
    // Then an NPC ball right beside the player, flying at it, ends the match.
    const Vec2 p = w.chars[kPlayer].pos;
    w.balls.push_back(dodge::core::Ball{{p.x + 1, p.y}, Dir::W, kNpc, w.nextBallId++, 1});
    step(w, kStand);
    REQUIRE(w.matchOver);
    const World over = w;
    dodge::core::startNextMatch(w);
    INFO(render(over) << render(w));
    CHECK(w.arena == fresh.arena);
    CHECK(w.rng == over.rng);
    CHECK_FALSE(w.rng == fresh.rng);
    CHECK(w.config == fresh.config);
    for (int who = 0; who < 2; ++who) {
        const auto& ch = w.chars[static_cast<std::size_t>(who)];
        const auto& f = fresh.chars[static_cast<std::size_t>(who)];
        CHECK(ch.pos == f.pos);
        CHECK(ch.pos == dodge::core::spawnPoint(w.arena, who));
        CHECK(ch.facing == f.facing);
        CHECK(ch.score == 0);
        CHECK(ch.cooldown == 0);
        CHECK_FALSE(ch.hit);
    }
    CHECK(w.balls.empty());
    CHECK_FALSE(w.matchOver);
    CHECK(w.winner == -1);
    CHECK(w.matchTick == 0);
    CHECK(w.match == over.match + 1);
    CHECK(w.tick == over.tick);
    CHECK(w.nextBallId >= over.nextBallId);
    // And the new match plays.
    const TickEvents ev = step(w, move(Dir::N));
    CHECK(ev.moved[kPlayer]);
    CHECK(w.matchTick == 1);
}

TEST_CASE("core: a throw during the cooldown does nothing, the cooldown counts down") {
    BoardOptions o;
    o.config.throwCooldown = 8;
    World w = worldFromAscii(
        {
            "@.......",
            "........",
            ".......N",
        },
        o);
    // Throw north, straight into the wall, every tick: only every 8th is taken.
    std::vector<int> throwTicks;
    std::vector<int> cooldowns;
    for (int t = 0; t < 20; ++t) {
        const int ballsBefore = w.nextBallId;
        const TickEvents ev = step(w, throwAt(Dir::N));
        if (ev.threw[kPlayer]) {
            throwTicks.push_back(t);
        } else {
            CHECK(w.nextBallId == ballsBefore); // a refused throw makes no ball
        }
        cooldowns.push_back(w.chars[kPlayer].cooldown);
    }
    CHECK(throwTicks == std::vector<int>{0, 8, 16});
    CHECK(cooldowns ==
          std::vector<int>{7, 6, 5, 4, 3, 2, 1, 0, 7, 6, 5, 4, 3, 2, 1, 0, 7, 6, 5, 4});
    // The other side's cooldown is its own.
    CHECK(w.chars[kNpc].cooldown == 0);
    const TickEvents ev = step(w, throwAt(Dir::N), throwAt(Dir::S));
    CHECK_FALSE(ev.threw[kPlayer]);
    CHECK(ev.threw[kNpc]);
}

TEST_CASE("core: throwCooldown 0 throws every tick, a refused throw keeps the cooldown") {
    BoardOptions o;
    o.config.throwCooldown = 0;
    World w = worldFromAscii({"@......", "......N"}, o);
    for (int t = 0; t < 5; ++t) {
        CHECK(step(w, throwAt(Dir::N)).threw[kPlayer]);
    }
    o.config.throwCooldown = 3;
    World v = worldFromAscii({"@......", "......N"}, o);
    step(v, throwAt(Dir::N));
    CHECK(v.chars[kPlayer].cooldown == 2);
    step(v, throwAt(Dir::N)); // refused: must not restart the cooldown
    CHECK(v.chars[kPlayer].cooldown == 1);
}

TEST_CASE("core: maxBallsPerSide caps the balls one side has in flight") {
    BoardOptions o;
    o.config.throwCooldown = 0;
    o.config.ballSpeed = 1;
    o.config.maxBallsPerSide = 2;
    World w = worldFromAscii(
        {
            "@...........",
            "............",
            "...........N",
        },
        o);
    auto count = [&](int owner) {
        int n = 0;
        for (const auto& b : w.balls) {
            n += b.owner == owner ? 1 : 0;
        }
        return n;
    };
    // East along row 0: 11 cells to fly, so the first balls live for a while.
    CHECK(step(w, throwAt(Dir::E)).threw[kPlayer]);
    CHECK(step(w, throwAt(Dir::E)).threw[kPlayer]);
    for (int t = 0; t < 5; ++t) {
        const TickEvents ev = step(w, throwAt(Dir::E), throwAt(Dir::N));
        INFO(render(w));
        CHECK_FALSE(ev.threw[kPlayer]);
        CHECK(count(kPlayer) == 2);
        CHECK(count(kNpc) <= 2);
    }
    // The NPC's cap is its own: it threw north balls although the player is at the cap.
    CHECK(w.nextBallId > 2);
    // When the first ball ends at the wall the player may throw again.
    int guard = 0;
    while (count(kPlayer) == 2 && guard++ < 20) {
        step(w, kStand);
    }
    CHECK(count(kPlayer) == 1);
    CHECK(step(w, throwAt(Dir::E)).threw[kPlayer]); // (the second ball meets the wall now)
    CHECK(count(kPlayer) >= 1);
    // Over a long run the cap is never exceeded.
    for (int t = 0; t < 200; ++t) {
        step(w,
             throwAt(dodge::core::kDirs[static_cast<std::size_t>(t % 4)]),
             throwAt(dodge::core::kDirs[static_cast<std::size_t>((t / 3) % 4)]));
        REQUIRE(count(kPlayer) <= 2);
        REQUIRE(count(kNpc) <= 2);
    }
}
